#include "blocks/sources/sine.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

Sine::Sine(double amplitude, double frequency, double phase, double bias)
    : amplitude_(amplitude), angular_frequency_(2.0 * M_PI * frequency), phase_(phase), bias_(bias) {
  if (frequency < 0.0) throw std::invalid_argument("'frequency' must not be negative (use 'phase' to flip the sign)");
  declare_output("out", 1, Feedthrough::kNone);
}

void Sine::calc_outputs(const Context& context) const {
  context.output(0)[0] = bias_ + amplitude_ * std::sin(angular_frequency_ * context.time() + phase_);
}

void register_sine(BlockRegistry& registry) {
  registry.add({"sine", "sources", "A sine wave; frequency in Hz.",
                {},
                {{"out", "1", "the wave"}},
                {{"amplitude", "number", "1", "peak deviation from bias", "inherited"},
                 {"frequency", "number (Hz)", "1", "cycles per second (not rad/s)", "Hz"},
                 {"phase", "number (rad)", "0", "phase at t = 0", "rad"},
                 {"bias", "number", "0", "offset added to the wave", "inherited"}},
                "out = bias + amplitude * sin(2*pi*frequency*t + phase)", UnitFlow::kFromParameter, "amplitude, bias"},
               [](const BlockParameters& p) {
                 p.require_alike({"amplitude", "bias"});
                 return std::make_unique<Sine>(p.number("amplitude", 1.0), p.number("frequency", 1.0),
                                               p.number("phase", 0.0), p.number("bias", 0.0));
               });
}

}  // namespace rigflow
