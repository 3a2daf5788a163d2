// pid: the continuous PID controller of pid_settings.h.
//   inputs: r (1, setpoint), y (1, measurement), track (1, only with tracking: true)
//   outputs: u (1): the limited command; u depends directly on r and y, not on track
//   states: the integral I, and the derivative filter's state (only when Kd != 0)
//   modes: the limit u is on (inside, below, above), and the side of zero e is on (for clamping)
//   zero crossings: v - lower, v - upper, and e (clamping only); all located exactly
// The discrete form (a `period`) is DiscretePid (discrete_pid.h); one registration serves both.
#pragma once

#include "blocks/control/pid_settings.h"
#include "framework/registry.h"

namespace rigflow {

class Pid : public PidBase {
 public:
  explicit Pid(const PidSettings& settings);
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;

 private:
  double unlimited(const Context& context) const;  // v
  bool integrator_clamped(const Context& context) const;
};

void register_pid(BlockRegistry& registry);

}  // namespace rigflow
