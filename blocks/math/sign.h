// sign: -1, 0 or +1 for each element of its input.
//   inputs: in (inherited width n)
//   outputs: out (n), dimensionless
//   parameters: none
//   equation: out[i] = +1 if in[i] > 0, -1 if in[i] < 0, 0 if in[i] == 0
//   modes (one per element, blocks/math/crossing_side.h): the side of zero the element is on,
//   frozen while integrating. An input that comes to rest exactly on 0 by integration keeps the
//   side it came from; one that is exactly 0 at the start or after a jump gives 0.
//   zero crossings (one per element): in[i] (never exactly 0, see crossing_side.h); the jumps
//   are located exactly, and an input that leaves 0 is followed at once.
#pragma once

#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Sign : public Block {
 public:
  Sign();
  std::string type_name() const override { return "sign"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;
};

void register_sign(BlockRegistry& registry);

}  // namespace rigflow
