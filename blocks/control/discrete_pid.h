// The pid block with a `period`: the controller of pid_settings.h sampled every period T, its
// integral and derivative filter discretised by forward Euler, backward Euler or Tustin.
//   inputs and output as the continuous pid (pid.h); u is held between samples
//   discrete states: s_I and s_D, what the integral and the filter carry to the next sample
//   at sample k, with alpha the new sample's weight of the method (pid_settings.h), h = N T:
//     I[k]  = s_I + alpha_I Ki T e[k]
//     xd[k] = (s_D + alpha_D h ed[k]) / (1 + alpha_D h),  ed = c r - y,  D[k] = Kd N (ed[k] - xd[k])
//     v[k]  = Kp (b r - y) + I[k] + D[k],  u[k] = min(max(v[k], lower), upper)
//     s_I  <- I[k] + (1 - alpha_I) Ki T e[k]  (unchanged while clamped)
//             + Kb T (u - v) with back-calculation, + Kt T (track - u) with tracking
//     s_D  <- xd[k] (1 - (1 - alpha_D) h) + (1 - alpha_D) h ed[k]
#pragma once

#include "blocks/control/pid_settings.h"
#include "framework/registry.h"

namespace rigflow {

class DiscretePid : public PidBase {
 public:
  explicit DiscretePid(const PidSettings& settings);
  void calc_outputs(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;

 private:
  struct Sample {
    double e, integral, filter_input, filter, v, u;
  };
  Sample sample(const Context& context) const;
  double integral_weight_, filter_weight_;
};

}  // namespace rigflow
