// discrete_state_space: a discrete linear time-invariant system, updated at the hits
// t_k = offset + k * period and held in between.
//   inputs: in (width m = columns of B)
//   outputs: out (width p = rows of C); depends directly on `in` only if D has a nonzero entry
//   parameters: A (n x n), B (n x m), C (p x n), D (p x m, default all zeros),
//               x0 (n values, default all zeros), period (s, > 0), offset (s, in [0, period), default 0)
//   equations: y[k] = C x[k] + D u[k]
//              x[k+1] = A x[k] + B u[k],  x[0] = x0
// The discrete state holds 2n numbers: x[k] in the first n, then scratch space for x[k+1], so that
// the update needs no temporary (evaluation never allocates). Before the first hit the output is 0.
#pragma once

#include <Eigen/Core>

#include "framework/registry.h"

namespace rigflow {

class DiscreteStateSpace : public Block {
 public:
  // An empty D (0 x 0) or x0 means all zeros.
  DiscreteStateSpace(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                     const Eigen::MatrixXd& d, const Eigen::VectorXd& x0, double period, double offset = 0.0);
  std::string type_name() const override { return "discrete_state_space"; }
  void calc_outputs(const Context& context) const override;  // only called at hits
  void update_discrete_state(const Context& context) const override;

  int num_model_states() const { return static_cast<int>(a_.rows()); }  // n

 private:
  Eigen::MatrixXd a_, b_, c_, d_;
  bool has_feedthrough_;
};

void register_discrete_state_space(BlockRegistry& registry);

}  // namespace rigflow
