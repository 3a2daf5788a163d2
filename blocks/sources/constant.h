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

 private:
  int value_;  // parameter index (tunable)
  int width_;
};

void register_constant(BlockRegistry& registry);

}  // namespace rigflow
