// derivative: a filtered derivative per element, continuous s / (time_constant s + 1), or with
// a `period` the backward difference (in[k] - in[k-1]) / period.
//   inputs: in (inherited); outputs: out (width of in)
//   continuous: state x per element, x' = (in - x) / tau, out = (in - x) / tau; x starts at 0
//     (or the diagram's `initial:`), so an input that starts away from 0 gives a decaying kick
//   discrete: discrete states, the previous input per element and whether there was one (the
//     first sample gives 0)
#pragma once

#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Derivative : public Block {
 public:
  // period 0: the continuous filtered derivative with `time_constant` > 0; period > 0: the
  // backward difference (time_constant unused).
  Derivative(double time_constant, double period);
  std::string type_name() const override { return "derivative"; }
  void resolve_widths(const std::vector<int>& input_widths) override;
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;

 private:
  double time_constant_, period_;
};

void register_derivative(BlockRegistry& registry);

}  // namespace rigflow
