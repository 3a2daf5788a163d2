#include "hwio/rate_gyro_input.h"

#include <algorithm>
#include <stdexcept>

namespace rigflow::hwio {

RateGyroInput::RateGyroInput(double scale, double zero, double range, double period, double noise, std::uint64_t seed,
                             Placement placement, const SensorModel& model)
    : HardwareBlock(placement), scale_(scale), zero_(zero), range_(range), noise_(noise), seed_(seed) {
  if (!(scale > 0)) throw std::invalid_argument("'scale' must be positive");
  if (!(range > 0)) throw std::invalid_argument("'range' must be positive");
  if (noise < 0) throw std::invalid_argument("'noise' must not be negative");
  declare_sensor("rate", "out", period, model);
}

void RateGyroInput::calc_outputs(const Context& context) const {
  output_sensor(context, [this](double raw) { return (raw - zero_) * scale_; });
}

void RateGyroInput::update_discrete_state(const Context& context) const {
  sample_sensor(context, noise_ > 0, seed_, [this](double rate, double normal) {
    return std::round(std::clamp(rate, -range_, range_) / scale_ + zero_ + noise_ * normal);
  });
}

void register_rate_gyro_input(BlockRegistry& registry) {
  std::vector<ParameterDoc> parameters = {
      {"scale", "number", "", "rad/s per ADC count", "rad/s"},
      {"zero", "number", "0", "ADC counts at zero rate, known to the reader (subtracted)", "1"},
      {"range", "number", "", "saturation of the gyro (rad/s)", "rad/s"},
      {"period", "number", "", "sample period (s)", "s"},
      {"noise", "number", "0", "standard deviation of added noise, in counts", "1"},
      {"seed", "integer", "1", "seed of the noise and of the bias drift", "1"}};
  for (ParameterDoc& doc : sensor_model_parameters("rad/s")) parameters.push_back(std::move(doc));
  registry.add({"rate_gyro_input", "hwio",
                "Rate gyro through an ADC: biased, noisy, saturated, quantised, delay samples late.",
                {{"rate", "1", "true angular rate (rad/s), offline", "rad/s"}},
                {{"out", "1", "measured rate (rad/s)", "rad/s"}},
                parameters,
                "raw = round(clamp(rate + b + w, -range, range) / scale + zero + noise n), "
                "out = (raw[k - delay] - zero) scale; b: bias, random walk of step bias_drift sqrt(period); "
                "w: white, standard deviation noise_density / sqrt(period)"},
               [](const BlockParameters& p) {
                 const SensorModel model = read_sensor_model(p);
                 const double range = p.number("range");
                 if (range > 0 && std::abs(model.bias) >= range)  // a bad range is the constructor's error
                   p.fail("bias", "'bias' (rad/s) must lie inside the range; the ADC counts at zero rate are 'zero'");
                 return std::make_unique<RateGyroInput>(p.number("scale"), p.number("zero", 0.0), range,
                                                        p.number("period"), p.number("noise", 0.0),
                                                        static_cast<std::uint64_t>(p.integer("seed", 1)),
                                                        placement_of(p), model);
               });
}

}  // namespace rigflow::hwio
