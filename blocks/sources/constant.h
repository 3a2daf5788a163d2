// constant: a fixed value.
//   outputs: out (width of `value`)
//   parameters: value (vector)
//   equation: out = value
#pragma once

#include "framework/registry.h"

namespace rigflow {

class Constant : public Block {
 public:
  explicit Constant(const Eigen::VectorXd& value);
  std::string type_name() const override { return "constant"; }
  void calc_outputs(const Context& context) const override;
  std::vector<Tunable> tunable_parameters() const override { return {{"value", static_cast<int>(value_.size())}}; }
  double tunable_value(int, int element) const override { return value_[element]; }
  void set_tunable(int, int element, double value) override { value_[element] = value; }

 private:
  Eigen::VectorXd value_;
};

void register_constant(BlockRegistry& registry);

}  // namespace rigflow
