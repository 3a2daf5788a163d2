// step: jumps from `before` to `after` at `time`. The jump is a zero crossing, so CVODE
// stops exactly on it.
//   outputs: out (1)
//   parameters: time (s), before, after
//   equation: out = before for t < time, after for t >= time
#pragma once

#include "framework/registry.h"

namespace rigflow {

class Step : public Block {
 public:
  Step(double time, double before, double after);
  std::string type_name() const override { return "step"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;

 private:
  double time_;
  // The levels are tunable set-points (parameter indices); the step time is not tunable (it
  // is an event already scheduled).
  int before_, after_;
};

void register_step(BlockRegistry& registry);

}  // namespace rigflow
