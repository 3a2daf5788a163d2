// propeller_thrust: a propeller on the bicycle's frame pushing sideways, used as a lean actuator.
//   inputs: command (1): commanded thrust, N (or commanded lean torque, N m, with command: torque)
//   outputs: thrust (1, N), lean_torque (1, N m), speed (1, propeller speed, rad/s),
//            power (1, estimated electrical power, W)
//   state: propeller speed w
//   parameters: thrust_coefficient k_T, power_coefficient k_P, time_constant tau, max_thrust,
//     arm, efficiency, reversible, command ("thrust" or "torque"), initial speed
//   equations: T_c = clamp(command [/ arm], -max_thrust or 0, max_thrust);
//     w_c = sign(T_c) sqrt(|T_c| / k_T);  tau w' = w_c - w;
//     thrust = k_T w |w|;  lean torque = arm * thrust;  power = k_P |w|^3 / efficiency.
//   Defaults, a hobby-size 15x5.5 inch propeller (D = 0.381 m) in air of density 1.225 kg/m^3:
//     static coefficients C_T ~ 0.10 and C_P ~ 0.04 are typical of such propellers in the
//     UIUC Propeller Data Site's static tests (T = C_T rho n^2 D^4, P = C_P rho n^3 D^5,
//     n in rev/s), giving k_T = C_T rho D^4 / (2 pi)^2 = 6.54e-5 N/(rad/s)^2 and
//     k_P = C_P rho D^5 / (2 pi)^3 = 1.59e-6 W/(rad/s)^3; max_thrust 30 N (about 3 kg, at
//     6500 rpm, the range of a low-kV motor on a 6-cell battery); motor and propeller speed
//     time constant 0.05 s (typical of brushless hobby motors); motor and controller efficiency
//     0.75; arm 1 m (height of the thrust line above the ground). The figures are estimates,
//     not a datasheet: set the parameters from your own propeller's measurements.
#pragma once

#include "framework/registry.h"

namespace rigflow {

struct PropellerParameters {
  double thrust_coefficient = 6.54e-5;  // N/(rad/s)^2
  double power_coefficient = 1.59e-6;   // W/(rad/s)^3
  double time_constant = 0.05;          // s
  double max_thrust = 30.0;             // N
  double arm = 1.0;                     // m
  double efficiency = 0.75;
  bool reversible = true;
  bool command_is_torque = false;
};

class PropellerThrust : public Block {
 public:
  PropellerThrust(const PropellerParameters& parameters, double initial_speed);
  std::string type_name() const override { return "propeller_thrust"; }
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;

  // The steady propeller speed for a command (after the limit).
  double commanded_speed(double command) const;

 private:
  PropellerParameters p_;
};

void register_propeller_thrust(BlockRegistry& registry);

}  // namespace rigflow
