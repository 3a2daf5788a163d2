// state_space: a continuous linear time-invariant system.
//   inputs: in (width m = columns of B)
//   outputs: out (width p = rows of C); depends directly on `in` only if D has a nonzero entry
//   parameters: A (n x n), B (n x m), C (p x n), D (p x m, default all zeros),
//               x0 (n values, default all zeros)
//   equations: dx/dt = A x + B u
//              y     = C x + D u
// The shapes must agree; a mismatch is reported naming both matrices and their sizes.
#pragma once

#include <Eigen/Core>

#include "framework/registry.h"

namespace rigflow {

class StateSpace : public Block {
 public:
  // An empty D (0 x 0) means all zeros. An empty x0 means all zeros.
  StateSpace(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
             const Eigen::MatrixXd& d = Eigen::MatrixXd(), const Eigen::VectorXd& x0 = Eigen::VectorXd());
  std::string type_name() const override { return "state_space"; }
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  // The nonzero entries of A, B, C and D (fixed when built), and their values.
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;

  const Eigen::MatrixXd& a() const { return a_; }
  const Eigen::MatrixXd& b() const { return b_; }
  const Eigen::MatrixXd& c() const { return c_; }
  const Eigen::MatrixXd& d() const { return d_; }

 private:
  Eigen::MatrixXd a_, b_, c_, d_;
  bool has_feedthrough_;
};

// Checks the shapes of A, B, C, D and x0 for a state-space model (continuous or discrete).
// Fills an empty D or x0 with zeros of the right size. Throws std::invalid_argument naming the
// mismatched matrices.
void check_state_space_shapes(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                              Eigen::MatrixXd& d, Eigen::VectorXd& x0);

void register_state_space(BlockRegistry& registry);

}  // namespace rigflow
