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
  // Element by element for a scalar k; every entry of a matrix (tunable: a zero may become nonzero).
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;

 private:
  int k_;  // parameter index: k, row-major, tunable
  Eigen::Index rows_, cols_;
  bool scalar_;
};

void register_gain(BlockRegistry& registry);

}  // namespace rigflow
