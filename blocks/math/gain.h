// gain: multiplies its input by a scalar or a matrix.
//   inputs: in (inherited for a scalar gain; columns of K for a matrix)
//   outputs: out (width of in; rows of K for a matrix)
//   parameters: k (number or matrix)
//   equation: out = k * in
#pragma once

#include <Eigen/Core>

#include "framework/registry.h"

namespace rigflow {

class Gain : public Block {
 public:
  explicit Gain(const Eigen::MatrixXd& k);  // 1x1 means scalar gain of any width
  std::string type_name() const override { return "gain"; }
  void calc_outputs(const Context& context) const override;
  std::vector<Tunable> tunable_parameters() const override { return {{"k", static_cast<int>(k_.size())}}; }
  double tunable_value(int, int element) const override { return k_(element / k_.cols(), element % k_.cols()); }
  void set_tunable(int, int element, double value) override { k_(element / k_.cols(), element % k_.cols()) = value; }

 private:
  Eigen::MatrixXd k_;
  bool scalar_;
};

void register_gain(BlockRegistry& registry);

}  // namespace rigflow
