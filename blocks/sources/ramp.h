// ramp: a constant that starts rising (or falling) at `start_time`. The kink at `start_time`
// is a zero crossing, so CVODE stops exactly on it and integrates a smooth right-hand side on
// either side.
//   outputs: out (1)
//   parameters: slope (per second, default 1), start_time (s, default 0),
//               initial_value (default 0)
//   equation: out = initial_value                                  for t < start_time
//             out = initial_value + slope * (t - start_time)       for t >= start_time
//   modes: 0 before the start, 1 from the start on; zero crossing: t - start_time
#pragma once

#include "framework/registry.h"

namespace rigflow {

class Ramp : public Block {
 public:
  Ramp(double slope, double start_time, double initial_value);
  std::string type_name() const override { return "ramp"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;

 private:
  double slope_, start_time_, initial_value_;
};

void register_ramp(BlockRegistry& registry);

}  // namespace rigflow
