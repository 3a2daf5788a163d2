// backlash: play of `width` between the input and the output, per element. The output stays
// where it is while the input moves inside the band out ± width/2, and is pushed along when the
// input presses on either edge.
//   inputs: in (inherited); outputs: out (width of in)
//   state y per element (starting at `initial`, or the diagram's `initial:`), out = y, and
//     g_up = in - width/2 - y,  g_down = in + width/2 - y,
//     y' = g_up / time_constant while pushed up, g_down / time_constant while pushed down, else 0.
//   Pushed, the output follows the edge as a first-order lag of `time_constant`; like
//   rate_limiter, a continuous block cannot see the input's own slope, and the lag is what lets it
//   notice, exactly, when the input turns back. As time_constant goes to 0 this is the ideal
//   backlash of Simulink's Backlash block.
//   modes (one per element): 0 in the band, 1 pushed up, 2 pushed down; frozen while integrating.
//   zero crossings (two per element): g_up (engages rising, releases falling) and g_down
//   (engages falling, releases rising). y' is continuous at each: nothing jumps.
#pragma once

#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Backlash : public Block {
 public:
  Backlash(double width, double time_constant, double initial);
  std::string type_name() const override { return "backlash"; }
  void resolve_widths(const std::vector<int>& input_widths) override;
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;

  enum Mode { kInBand = 0, kPushedUp = 1, kPushedDown = 2 };

 private:
  double half_width_, time_constant_, initial_;
};

void register_backlash(BlockRegistry& registry);

}  // namespace rigflow
