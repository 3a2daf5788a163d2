#include "hwio/pulse_output.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace rigflow::hwio {

PulseOutput::PulseOutput(std::string type, const std::string& input, double lower, double upper, double base,
                         double gain, double resolution, double period, Placement placement)
    : HardwareBlock(placement), type_(std::move(type)), lower_(lower), upper_(upper), base_(base), gain_(gain), resolution_(resolution) {
  if (!(resolution > 0)) throw std::invalid_argument("'resolution' must be positive");
  declare_channel(input, "applied", period);
}

void PulseOutput::calc_outputs(const Context& context) const {
  output_channel(context, [this](double raw) { return (raw * resolution_ - base_) / gain_; });
}

void PulseOutput::update_discrete_state(const Context& context) const {
  sample_channel(context, false, 0, [this](double command, double) {
    return std::round((base_ + std::clamp(command, lower_, upper_) * gain_) / resolution_);
  });
}

std::unique_ptr<PulseOutput> make_esc_output(double min_pulse, double max_pulse, double resolution, double period, Placement placement) {
  if (!(min_pulse > 0) || !(max_pulse > min_pulse))
    throw std::invalid_argument("pulses must satisfy 0 < min_pulse < max_pulse");
  return std::make_unique<PulseOutput>("esc_output", "throttle", 0.0, 1.0, min_pulse, max_pulse - min_pulse,
                                       resolution, period, placement);
}

std::unique_ptr<PulseOutput> make_steering_output(double limit, double center_pulse, double pulse_per_radian,
                                                  double resolution, double period, Placement placement) {
  if (!(limit > 0)) throw std::invalid_argument("'limit' must be positive");
  if (!(pulse_per_radian != 0)) throw std::invalid_argument("'pulse_per_radian' must not be zero");
  if (!(center_pulse > std::abs(pulse_per_radian) * limit))
    throw std::invalid_argument("the pulse would become negative at the travel limit");
  return std::make_unique<PulseOutput>("steering_output", "angle", -limit, limit, center_pulse, pulse_per_radian,
                                       resolution, period, placement);
}

void register_esc_output(BlockRegistry& registry) {
  registry.add({"esc_output", "hwio", "Propeller ESC: throttle as a servo pulse, quantised, one sample late.",
                {{"throttle", "1", "throttle command (0..1)", "1"}},
                {{"applied", "1", "throttle reaching the ESC, offline", "1"}},
                {{"min_pulse", "number", "1 ms", "pulse at zero throttle (s)", "s"},
                 {"max_pulse", "number", "2 ms", "pulse at full throttle (s)", "s"},
                 {"resolution", "number", "1 us", "pulse timer resolution (s)", "s"},
                 {"period", "number", "", "update period (s)", "s"}},
                "raw = round((min_pulse + clamp(throttle, 0, 1) (max_pulse - min_pulse)) / resolution)"},
               [](const BlockParameters& p) {
                 return make_esc_output(p.number("min_pulse", 1e-3), p.number("max_pulse", 2e-3),
                                        p.number("resolution", 1e-6), p.number("period"), placement_of(p));
               });
}

void register_steering_output(BlockRegistry& registry) {
  registry.add({"steering_output", "hwio", "Steering servo: angle as a pulse, limited, quantised, one sample late.",
                {{"angle", "1", "steering angle command (rad)", "rad"}},
                {{"applied", "1", "steering angle reached, offline (rad)", "rad"}},
                {{"limit", "number", "", "travel: +-limit (rad)", "rad"},
                 {"center_pulse", "number", "1.5 ms", "pulse at zero angle (s)", "s"},
                 {"pulse_per_radian", "number", "0.5 ms / (pi/4)", "pulse change per radian (s/rad)", "s/rad"},
                 {"resolution", "number", "1 us", "pulse timer resolution (s)", "s"},
                 {"period", "number", "", "update period (s)", "s"}},
                "raw = round((center_pulse + clamp(angle, -limit, limit) pulse_per_radian) / resolution)"},
               [](const BlockParameters& p) {
                 return make_steering_output(p.number("limit"), p.number("center_pulse", 1.5e-3),
                                             p.number("pulse_per_radian", 0.5e-3 / (std::numbers::pi / 4)),
                                             p.number("resolution", 1e-6), p.number("period"), placement_of(p));
               });
}

}  // namespace rigflow::hwio
