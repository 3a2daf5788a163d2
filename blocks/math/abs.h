// abs: the absolute value of each element.
//   inputs: in (inherited width n)
//   outputs: out (n)
//   parameters: none
//   equation: out[i] = |in[i]|
//   modes (one per element): non-negative, negative — chosen by update_modes and frozen while
//   integrating, so out = in or out = -in is smooth between events.
//   zero crossings (one per element): in[i]; the kink at zero is located exactly.
#pragma once

#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Abs : public Block {
 public:
  Abs();
  std::string type_name() const override { return "abs"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

  enum Mode { kNonNegative = 0, kNegative = 1 };
};

void register_abs(BlockRegistry& registry);

}  // namespace rigflow
