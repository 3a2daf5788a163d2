// zero_order_hold: samples its input at the hits t = offset + k * period and holds the value
// until the next hit.
//   inputs: in (inherited width n)
//   outputs: out (n); depends directly on `in` (at a hit the output is the input at that instant)
//   parameters: period (s, > 0), offset (s, in [0, period), default 0)
//   equation: out(t) = in(t_k) for t_k <= t < t_(k+1), t_k = offset + k * period
// Before the first hit (t < offset) the output is 0, like every discrete output.
#pragma once

#include "framework/registry.h"

namespace rigflow {

class ZeroOrderHold : public Block {
 public:
  ZeroOrderHold(double period, double offset = 0.0);
  std::string type_name() const override { return "zero_order_hold"; }
  void calc_outputs(const Context& context) const override;  // only called at hits
};

void register_zero_order_hold(BlockRegistry& registry);

}  // namespace rigflow
