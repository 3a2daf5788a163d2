#include "hwio/analog_input.h"

#include <algorithm>
#include <stdexcept>

namespace rigflow::hwio {

AnalogInput::AnalogInput(double scale, double offset, int bits, double period, double noise, std::uint64_t seed,
                         Placement placement, const SensorModel& model)
    : HardwareBlock(placement), scale_(scale), offset_(offset), noise_(noise), seed_(seed) {
  if (!(scale > 0)) throw std::invalid_argument("'scale' must be positive");
  if (bits < 1 || bits > 24) throw std::invalid_argument("'bits' must lie in 1..24");
  if (noise < 0) throw std::invalid_argument("'noise' must not be negative");
  full_scale_ = std::ldexp(1.0, bits) - 1.0;
  declare_sensor("in", "out", period, model);
}

void AnalogInput::calc_outputs(const Context& context) const {
  output_sensor(context, [this](double raw) { return raw * scale_ + offset_; });
}

void AnalogInput::update_discrete_state(const Context& context) const {
  sample_sensor(context, noise_ > 0, seed_, [this](double value, double normal) {
    return std::clamp(std::round((value - offset_) / scale_ + noise_ * normal), 0.0, full_scale_);
  });
}

void register_analog_input(BlockRegistry& registry) {
  std::vector<ParameterDoc> parameters = {
      {"scale", "number", "", "SI units per ADC count", "any"},
      {"offset", "number", "0", "value at count 0", "inherited"},
      {"bits", "integer", "12", "ADC resolution (1..24)", "1"},
      {"period", "number", "", "sample period (s)", "s"},
      {"noise", "number", "0", "standard deviation of added noise, in counts", "1"},
      {"seed", "integer", "1", "seed of the noise and of the bias drift", "1"}};
  for (ParameterDoc& doc : sensor_model_parameters("inherited")) parameters.push_back(std::move(doc));
  registry.add({"analog_input", "hwio", "ADC input: clipped to the converter's range, quantised, delay samples late.",
                {{"in", "1", "true value (SI), offline"}},
                {{"out", "1", "measured value (SI)"}},
                parameters,
                "raw = clamp(round((in + b + w - offset) / scale + noise n), 0, 2^bits - 1), out = raw[k - delay] scale + offset; "
                "b: bias, w: white noise (see rate_gyro_input)", UnitFlow::kSameAsInputs},
               [](const BlockParameters& p) {
                 const SensorModel model = read_sensor_model(p);
                 const int bits = p.integer("bits", 12);
                 if (bits < 1 || bits > 24) p.fail("bits", "'bits' must lie in 1..24, not " + std::to_string(bits));
                 return std::make_unique<AnalogInput>(p.number("scale"), p.number("offset", 0.0), bits,
                                                      p.number("period"), p.number("noise", 0.0),
                                                      static_cast<std::uint64_t>(p.integer("seed", 1)), placement_of(p), model);
               });
}

}  // namespace rigflow::hwio
