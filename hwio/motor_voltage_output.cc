#include "hwio/motor_voltage_output.h"

#include <algorithm>
#include <stdexcept>

namespace rigflow::hwio {

MotorVoltageOutput::MotorVoltageOutput(double limit, double pwm_steps, double period, Placement placement)
    : HardwareBlock(placement), limit_(limit), pwm_steps_(pwm_steps) {
  if (!(limit > 0)) throw std::invalid_argument("'limit' must be positive");
  if (!(pwm_steps >= 1)) throw std::invalid_argument("'pwm_steps' must be at least 1");
  declare_channel("command", "applied", period);
}

void MotorVoltageOutput::calc_outputs(const Context& context) const {
  output_channel(context, [this](double raw) { return raw * limit_ / pwm_steps_; });
}

void MotorVoltageOutput::update_discrete_state(const Context& context) const {
  sample_channel(context, false, 0, [this](double command, double) {
    return std::round(std::clamp(command, -limit_, limit_) / limit_ * pwm_steps_);
  });
}

void register_motor_voltage_output(BlockRegistry& registry) {
  registry.add({"motor_voltage_output", "hwio", "PWM motor drive: saturated, quantised, one sample late.",
                {{"command", "1", "commanded voltage (V)", "V"}},
                {{"applied", "1", "voltage at the motor (V), offline", "V"}},
                {{"limit", "number", "", "supply voltage: the command saturates at +-limit", "V"},
                 {"pwm_steps", "number", "1000", "PWM counts at full duty", "1"},
                 {"period", "number", "", "update period (s)", "s"}},
                "raw = round(clamp(command, -limit, limit) / limit * pwm_steps), applied = raw_prev limit / pwm_steps"},
               [](const BlockParameters& p) {
                 return std::make_unique<MotorVoltageOutput>(p.number("limit"), p.number("pwm_steps", 1000.0),
                                                             p.number("period"), placement_of(p));
               });
}

}  // namespace rigflow::hwio
