// rate_limiter: the output follows the input, but never faster than `rising` per second up nor
// `falling` per second down, per element.
//   inputs: in (inherited); outputs: out (width of in)
//   state y per element (starting at `initial`, or the diagram's `initial:`), out = y, and
//     v = (in - y) / time_constant,   y' = rising if v > rising, falling if v < falling, else v.
//   While the slope is within the limits the output lags the input as a first-order filter with
//   `time_constant`; a continuous block cannot know its input's own slope, so it compares the
//   slope it would need to catch up, v, with the limits instead. The form is that of the
//   Modelica Standard Library's Modelica.Blocks.Nonlinear.SlewRateLimiter (docs/block-library.md).
//   modes (one per element): 0 tracking, 1 rising at the limit, 2 falling at the limit; frozen
//   while integrating.
//   zero crossings (two per element): v - rising and v - falling, so that where a limit
//   engages or releases is located exactly. y' is continuous there: nothing jumps.
#pragma once

#include <vector>

#include "framework/registry.h"

namespace rigflow {

class RateLimiter : public Block {
 public:
  RateLimiter(double rising, double falling, double time_constant, double initial);
  std::string type_name() const override { return "rate_limiter"; }
  void resolve_widths(const std::vector<int>& input_widths) override;
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;

  enum Mode { kTracking = 0, kRising = 1, kFalling = 2 };

 private:
  double catch_up_slope(const Context& context, int i) const;

  double time_constant_, initial_;
  int rising_, falling_;  // tunable parameter indices
};

void register_rate_limiter(BlockRegistry& registry);

}  // namespace rigflow
