// multiport_switch: a control input chooses one of N data inputs.
//   inputs: control (width 1), in1, in2, ..., inN (one inherited width n)
//   outputs: out (n)
//   parameters: inputs: N (>= 1, default 2)
//   equation: out = in_k with k = round(control) (one-based; ties away from zero), clipped to
//   [1, N]: a control below 1.5 picks in1, one at or above N - 0.5 picks inN.
//   mode (one, blocks/math/levels.h): the chosen k, frozen while integrating.
//   zero crossings (two): control - (k - 1/2) and control - (k + 1/2) of the current k (constants
//   at the clipped ends), so the solver stops exactly where the choice changes.
#pragma once

#include <string>
#include <vector>

#include "blocks/math/levels.h"
#include "framework/registry.h"

namespace rigflow {

class MultiportSwitch : public Block {
 public:
  explicit MultiportSwitch(int inputs);
  std::string type_name() const override { return "multiport_switch"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

 private:
  Levels levels_;
};

void register_multiport_switch(BlockRegistry& registry);

}  // namespace rigflow
