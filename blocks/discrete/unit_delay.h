// unit_delay: delays its input by one sample period (z^-1).
//   inputs: in (width n)
//   outputs: out (n); no direct feedthrough, so it breaks algebraic loops
//   parameters: x0 (initial value, default 0; its length sets n), period (s, > 0),
//               offset (s, in [0, period), default 0)
//   equations, at the hits t_k = offset + k * period:
//     out(t_k) = x[k];  x[k+1] = in(t_k);  x[0] = x0
//   and out holds between hits. Before the first hit (t < offset) the output is 0.
#pragma once

#include <Eigen/Core>

#include "framework/registry.h"

namespace rigflow {

class UnitDelay : public Block {
 public:
  UnitDelay(const Eigen::VectorXd& x0, double period, double offset = 0.0);
  std::string type_name() const override { return "unit_delay"; }
  void calc_outputs(const Context& context) const override;  // only called at hits
  void update_discrete_state(const Context& context) const override;

 private:
  int width_;
};

void register_unit_delay(BlockRegistry& registry);

}  // namespace rigflow
