// motor_voltage_output: a motor driven by a PWM H-bridge.
//   inputs: command (V)
//   outputs: applied (V; offline, what reaches the motor)
//   parameters: limit (V, > 0: the supply; the command saturates at +-limit),
//               pwm_steps (PWM counts at full duty, > 0, default 1000), period (s)
//   equations (offline), at each hit t_k:
//     raw_k = round(clamp(command(t_k), -limit, limit) / limit * pwm_steps)
//     applied(t_k) = raw_{k-1} * limit / pwm_steps      (one sample late). On the rig: applied = command.
#pragma once

#include "hwio/hardware_block.h"

namespace rigflow::hwio {

class MotorVoltageOutput : public HardwareBlock {
 public:
  MotorVoltageOutput(double limit, double pwm_steps, double period, Placement placement = Placement::kModel);
  std::string type_name() const override { return "motor_voltage_output"; }
  void calc_outputs(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;

 private:
  double limit_, pwm_steps_;
};

void register_motor_voltage_output(BlockRegistry& registry);

}  // namespace rigflow::hwio
