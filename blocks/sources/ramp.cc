#include "blocks/sources/ramp.h"

namespace rigflow {

Ramp::Ramp(double slope, double start_time, double initial_value)
    : slope_(slope), start_time_(start_time), initial_value_(initial_value) {
  declare_output("out", 1, Feedthrough::kNone);
  declare_zero_crossings(1);
  declare_modes(1);  // 0 before the start, 1 from the start on
}

void Ramp::calc_outputs(const Context& context) const {
  // The frozen mode, not the sign of t - start_time, picks the branch: between events the
  // output is then a smooth function of t, even while the solver probes past the kink.
  const bool started = context.modes()[0] != 0;
  context.output(0)[0] = started ? initial_value_ + slope_ * (context.time() - start_time_) : initial_value_;
}

void Ramp::calc_zero_crossings(const Context& context) const {
  context.zero_crossings()[0] = context.time() - start_time_;
}

void Ramp::update_modes(const Context& context) const {
  context.modes()[0] = context.time() >= start_time_ ? 1 : 0;
}

void register_ramp(BlockRegistry& registry) {
  registry.add({"ramp", "sources", "A value that starts changing at a constant rate at `start_time`, located exactly.",
                {},
                {{"out", "1", "the ramp"}},
                {{"slope", "number (1/s)", "1", "rate of change from start_time on", "any"},
                 {"start_time", "number (s)", "0", "when the ramp starts", "s"},
                 {"initial_value", "number", "0", "value before the start", "inherited"}},
                "out = initial_value (t < start_time), initial_value + slope*(t - start_time) (t >= start_time)"},
               [](const BlockParameters& p) {
                 return std::make_unique<Ramp>(p.number("slope", 1.0), p.number("start_time", 0.0),
                                               p.number("initial_value", 0.0));
               });
}

}  // namespace rigflow
