#include "hwio/hardware_block.h"

#include <numbers>
#include <stdexcept>

namespace rigflow::hwio {

void HardwareBlock::declare_ports(const std::string& input_name, const std::string& output_name, double period,
                                  const Eigen::VectorXd& discrete_state) {
  if (!(period > 0) || !std::isfinite(period)) throw std::invalid_argument("'period' must be positive");
  declare_input(input_name, 1);
  declare_output(output_name, 1, on_rig_ ? Feedthrough::kAll : Feedthrough::kNone);
  declare_discrete_state(discrete_state);
  declare_sample_period(period);
}

void HardwareBlock::declare_channel(const std::string& input_name, const std::string& output_name, double period) {
  declare_ports(input_name, output_name, period, Eigen::VectorXd::Zero(2));
}

void HardwareBlock::declare_sensor(const std::string& input_name, const std::string& output_name, double period,
                                   const SensorModel& model) {
  Eigen::VectorXd state = Eigen::VectorXd::Zero(model.delay + 2);
  state[2] = model.bias;
  declare_ports(input_name, output_name, period, state);
  delay_ = model.delay;
  white_sigma_ = model.noise_density / std::sqrt(period);
  drift_step_ = model.bias_drift * std::sqrt(period);
}

SensorModel read_sensor_model(const BlockParameters& p) {
  SensorModel model;
  const auto not_negative = [&p](const char* key) {
    const double value = p.number(key, 0.0);
    if (!(value >= 0) || !std::isfinite(value)) p.fail(key, std::string("'") + key + "' must not be negative");
    return value;
  };
  model.noise_density = not_negative("noise_density");
  model.bias_drift = not_negative("bias_drift");
  model.bias = p.number("bias", 0.0);
  if (!std::isfinite(model.bias)) p.fail("bias", "'bias' must be finite");
  model.delay = p.integer("delay", 1);
  if (model.delay < 1 || model.delay > kMaxSensorDelay)
    p.fail("delay", "'delay' must be a whole number of samples in 1.." + std::to_string(kMaxSensorDelay) + ", not " +
                        std::to_string(model.delay));
  return model;
}

std::vector<ParameterDoc> sensor_model_parameters(const std::string& unit) {
  return {{"noise_density", "number", "0",
           "white noise density, in the output's unit per sqrt(Hz), written as a bare SI number: "
           "per-sample standard deviation noise_density / sqrt(period)",
           "any"},
          {"bias", "number", "0", "bias at the first sample, not known to the reader", unit},
          {"bias_drift", "number", "0",
           "random walk of the bias, in the output's unit per s per sqrt(Hz), a bare SI number: "
           "per-sample step of standard deviation bias_drift sqrt(period)",
           "any"},
          {"delay", "integer", "1", "samples from sampling to the output (1..1000)", "1"}};
}

double HardwareBlock::gaussian(std::uint64_t seed, std::uint64_t counter) {
  // splitmix64 of (seed, counter) gives two uniform numbers; Box-Muller makes them normal.
  auto mix = [](std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  const std::uint64_t a = mix(seed * 0x100000001B3ULL ^ (2 * counter));
  const std::uint64_t b = mix(seed * 0x100000001B3ULL ^ (2 * counter + 1));
  const double u1 = (static_cast<double>(a >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
  const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace rigflow::hwio
