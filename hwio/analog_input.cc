#include "hwio/analog_input.h"

#include <algorithm>
#include <stdexcept>

namespace rigflow::hwio {

AnalogInput::AnalogInput(double scale, double offset, int bits, double period, double noise, std::uint64_t seed, Placement placement)
    : HardwareBlock(placement), scale_(scale), offset_(offset), noise_(noise), seed_(seed) {
  if (!(scale > 0)) throw std::invalid_argument("'scale' must be positive");
  if (bits < 1 || bits > 24) throw std::invalid_argument("'bits' must lie in 1..24");
  if (noise < 0) throw std::invalid_argument("'noise' must not be negative");
  full_scale_ = std::ldexp(1.0, bits) - 1.0;
  declare_channel("in", "out", period);
}

void AnalogInput::calc_outputs(const Context& context) const {
  output_channel(context, [this](double raw) { return raw * scale_ + offset_; });
}

void AnalogInput::update_discrete_state(const Context& context) const {
  sample_channel(context, noise_ > 0, seed_, [this](double value, double normal) {
    return std::clamp(std::round((value - offset_) / scale_ + noise_ * normal), 0.0, full_scale_);
  });
}

void register_analog_input(BlockRegistry& registry) {
  registry.add({"analog_input", "hwio", "ADC input: clipped to the converter's range, quantised, one sample late.",
                {{"in", "1", "true value (SI), offline"}},
                {{"out", "1", "measured value (SI)"}},
                {{"scale", "number", "", "SI units per ADC count", "any"},
                 {"offset", "number", "0", "value at count 0", "inherited"},
                 {"bits", "integer", "12", "ADC resolution (1..24)", "1"},
                 {"period", "number", "", "sample period (s)", "s"},
                 {"noise", "number", "0", "standard deviation of added noise, in counts", "1"},
                 {"seed", "integer", "1", "seed of the noise", "1"}},
                "raw = clamp(round((in - offset) / scale + noise n), 0, 2^bits - 1), out = raw_prev scale + offset", UnitFlow::kSameAsInputs},
               [](const BlockParameters& p) {
                 return std::make_unique<AnalogInput>(p.number("scale"), p.number("offset", 0.0), p.integer("bits", 12),
                                                      p.number("period"), p.number("noise", 0.0),
                                                      static_cast<std::uint64_t>(p.integer("seed", 1)), placement_of(p));
               });
}

}  // namespace rigflow::hwio
