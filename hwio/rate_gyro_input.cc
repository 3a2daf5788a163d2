#include "hwio/rate_gyro_input.h"

#include <algorithm>
#include <stdexcept>

namespace rigflow::hwio {

RateGyroInput::RateGyroInput(double scale, double bias, double range, double period, double noise, std::uint64_t seed, Placement placement)
    : HardwareBlock(placement), scale_(scale), bias_(bias), range_(range), noise_(noise), seed_(seed) {
  if (!(scale > 0)) throw std::invalid_argument("'scale' must be positive");
  if (!(range > 0)) throw std::invalid_argument("'range' must be positive");
  if (noise < 0) throw std::invalid_argument("'noise' must not be negative");
  declare_channel("rate", "out", period);
}

void RateGyroInput::calc_outputs(const Context& context) const {
  output_channel(context, [this](double raw) { return (raw - bias_) * scale_; });
}

void RateGyroInput::update_discrete_state(const Context& context) const {
  sample_channel(context, noise_ > 0, seed_, [this](double rate, double normal) {
    return std::round(std::clamp(rate, -range_, range_) / scale_ + bias_ + noise_ * normal);
  });
}

void register_rate_gyro_input(BlockRegistry& registry) {
  registry.add({"rate_gyro_input", "hwio", "Rate gyro through an ADC: saturated, quantised, one sample late.",
                {{"rate", "1", "true angular rate (rad/s), offline", "rad/s"}},
                {{"out", "1", "measured rate (rad/s)", "rad/s"}},
                {{"scale", "number", "", "rad/s per ADC count", "rad/s"},
                 {"bias", "number", "0", "ADC counts at zero rate", "1"},
                 {"range", "number", "", "saturation of the gyro (rad/s)", "rad/s"},
                 {"period", "number", "", "sample period (s)", "s"},
                 {"noise", "number", "0", "standard deviation of added noise, in counts", "1"},
                 {"seed", "integer", "1", "seed of the noise", "1"}},
                "raw = round(clamp(rate, -range, range) / scale + bias + noise n), out = (raw_prev - bias) scale"},
               [](const BlockParameters& p) {
                 return std::make_unique<RateGyroInput>(p.number("scale"), p.number("bias", 0.0), p.number("range"),
                                                        p.number("period"), p.number("noise", 0.0),
                                                        static_cast<std::uint64_t>(p.integer("seed", 1)), placement_of(p));
               });
}

}  // namespace rigflow::hwio
