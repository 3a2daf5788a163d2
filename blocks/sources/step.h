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
  // The levels are set-points; the step time is not tunable (it is an event already scheduled).
  std::vector<Tunable> tunable_parameters() const override { return {{"before", 1}, {"after", 1}}; }
  double tunable_value(int parameter, int) const override { return parameter == 0 ? before_ : after_; }
  void set_tunable(int parameter, int, double value) override { (parameter == 0 ? before_ : after_) = value; }

 private:
  double time_, before_, after_;
};

void register_step(BlockRegistry& registry);

}  // namespace rigflow
