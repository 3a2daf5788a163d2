// switch: passes in1 while the control input meets a criterion, else in2 (Simulink's Switch).
//   inputs: in1 (inherited width n), control (width 1, or n for a choice per element),
//   in2 (width n)
//   outputs: out (n)
//   parameters: criterion: >= | > | != (default >=), threshold (default 0, in the unit of control)
//   equation: out[i] = in1[i] if control[c] CRITERION threshold else in2[i], c = i for a vector
//   control, 0 for a scalar one
//   modes (one per control element, blocks/math/crossing_side.h): the side of zero of
//   control - threshold, frozen while integrating. ">=" passes in1 while the control sits exactly
//   on the threshold (from the start or after a jump); "!=" passes in2 only then.
//   zero crossings (one per control element): control - threshold (never exactly 0, see
//   crossing_side.h); the switch-overs are located exactly.
#pragma once

#include <string>
#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Switch : public Block {
 public:
  enum class Criterion { kGreaterEqual, kGreater, kNotEqual };
  Switch(Criterion criterion, double threshold);
  std::string type_name() const override { return "switch"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

  enum Port { kIn1 = 0, kControl = 1, kIn2 = 2 };

 private:
  Criterion criterion_;
  double threshold_;
};

void register_switch(BlockRegistry& registry);

}  // namespace rigflow
