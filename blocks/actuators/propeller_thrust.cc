#include "blocks/actuators/propeller_thrust.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rigflow {

PropellerThrust::PropellerThrust(const PropellerParameters& parameters, double initial_speed) : p_(parameters) {
  if (!(p_.thrust_coefficient > 0)) throw std::invalid_argument("'thrust_coefficient' must be positive");
  if (!(p_.power_coefficient >= 0)) throw std::invalid_argument("'power_coefficient' must not be negative");
  if (!(p_.time_constant > 0)) throw std::invalid_argument("'time_constant' must be positive");
  if (!(p_.max_thrust > 0)) throw std::invalid_argument("'max_thrust' must be positive");
  if (!(p_.efficiency > 0 && p_.efficiency <= 1)) throw std::invalid_argument("'efficiency' must lie in (0, 1]");
  if (!std::isfinite(p_.arm) || p_.arm == 0.0) throw std::invalid_argument("'arm' must be non-zero");
  if (!p_.reversible && initial_speed < 0)
    throw std::invalid_argument("'speed' must not be negative for a propeller that is not reversible");
  declare_input("command", 1);
  declare_output("thrust", 1, Feedthrough::kNone);
  declare_output("lean_torque", 1, Feedthrough::kNone);
  declare_output("speed", 1, Feedthrough::kNone);
  declare_output("power", 1, Feedthrough::kNone);
  declare_continuous_state(Eigen::VectorXd::Constant(1, initial_speed), {"speed"});
}

double PropellerThrust::commanded_speed(double command) const {
  double thrust = p_.command_is_torque ? command / p_.arm : command;
  thrust = std::clamp(thrust, p_.reversible ? -p_.max_thrust : 0.0, p_.max_thrust);
  const double speed = std::sqrt(std::abs(thrust) / p_.thrust_coefficient);
  return thrust < 0 ? -speed : speed;
}

void PropellerThrust::calc_outputs(const Context& context) const {
  const double speed = context.state()[0];
  const double thrust = p_.thrust_coefficient * speed * std::abs(speed);
  context.output(0)[0] = thrust;
  context.output(1)[0] = p_.arm * thrust;
  context.output(2)[0] = speed;
  context.output(3)[0] = p_.power_coefficient * std::pow(std::abs(speed), 3) / p_.efficiency;
}

void PropellerThrust::calc_derivatives(const Context& context) const {
  const double speed = context.state()[0];
  context.derivative()[0] = (commanded_speed(context.input(0)[0]) - speed) / p_.time_constant;
}

void register_propeller_thrust(BlockRegistry& registry) {
  const PropellerParameters d;
  registry.add(
      {"propeller_thrust", "actuators",
       "Propeller lean actuator: first-order motor speed lag, thrust k_T w^2, thrust limit, torque = thrust x arm.",
       {{"command", "1", "commanded thrust, N (or lean torque, N m, with command: torque)"}},
       {{"thrust", "1", "N", "N"}, {"lean_torque", "1", "arm x thrust, N m", "N*m"},
        {"speed", "1", "propeller speed, rad/s", "rad/s"},
        {"power", "1", "estimated electrical power, W", "W"}},
       {{"thrust_coefficient", "number", "6.54e-5", "k_T, N/(rad/s)^2 (15x5.5 inch propeller, C_T 0.10)", "N*s^2/rad^2"},
        {"power_coefficient", "number", "1.59e-6", "k_P, W/(rad/s)^3 (C_P 0.04)", "W*s^3/rad^3"},
        {"time_constant", "number", "0.05", "motor speed time constant, s", "s"},
        {"max_thrust", "number", "30", "thrust limit, N", "N"},
        {"arm", "number", "1", "lever arm of the thrust about the lean axis, m", "m"},
        {"efficiency", "number", "0.75", "motor and controller efficiency", "1"},
        {"reversible", "boolean", "true", "whether the propeller can push both ways", "none"},
        {"command", "one of: thrust, torque", "thrust", "what the input commands", "none"},
        {"speed", "number", "0", "initial propeller speed, rad/s", "rad/s"}},
       "w_c = sign(T_c) sqrt(|T_c|/k_T), tau w' = w_c - w, thrust = k_T w|w|, torque = arm thrust, "
       "power = k_P |w|^3 / efficiency"},
      [d](const BlockParameters& p) {
        PropellerParameters parameters;
        parameters.thrust_coefficient = p.number("thrust_coefficient", d.thrust_coefficient);
        parameters.power_coefficient = p.number("power_coefficient", d.power_coefficient);
        parameters.time_constant = p.number("time_constant", d.time_constant);
        parameters.max_thrust = p.number("max_thrust", d.max_thrust);
        parameters.arm = p.number("arm", d.arm);
        parameters.efficiency = p.number("efficiency", d.efficiency);
        parameters.reversible = p.boolean("reversible", d.reversible);
        const std::string command = p.text("command", "thrust");
        if (command != "thrust" && command != "torque") p.fail("command", "'command' must be thrust or torque");
        parameters.command_is_torque = command == "torque";
        return std::make_unique<PropellerThrust>(parameters, p.number("speed", 0.0));
      });
}

}  // namespace rigflow
