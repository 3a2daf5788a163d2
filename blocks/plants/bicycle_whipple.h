// bicycle_whipple: the nonlinear Whipple bicycle: rear wheel, rear frame with rider, front
// handlebar and fork, front wheel; knife-edge wheels rolling without slip on flat ground.
//   inputs: lean_torque (1, on the rear frame about the heading axis, reacting on the ground),
//           steer_torque (1, between front and rear frames), drive_torque (1, between rear
//           frame and rear wheel, positive driving forward)
//   outputs: state (4) = [lean, steer, lean rate, steer rate]; lean, steer, lean_rate,
//     steer_rate, yaw, yaw_rate, pitch, rear_wheel_rate, forward_speed, energy (1 each);
//     rear_contact (2) and front_contact (2): ground-plane points [x, y]
//   states: x, y (rear contact), yaw, lean, steer, rear_wheel_angle, front_wheel_angle,
//     lean_rate, steer_rate, rear_wheel_rate
//   parameters: initial x, y, yaw, lean, steer, lean_rate, steer_rate, speed (forward speed;
//     the rear wheel rate starts at -speed / r_R), and every bicycle parameter
//     (bicycle_parameters.h; defaults: the benchmark of Meijaard et al. 2007)
//   equations: Kane's equations M(q) u' = f(q, u) + [lean torque, steer torque, -drive torque]
//     for u = [lean rate, steer rate, rear wheel rate], pitch from the front contact constraint
//     (blocks/plants/bicycle_kinematics.h, docs/bicycle.md). Axes: x forward, y right, z down;
//     lean and steer positive to the right; a wheel rolling forward turns negatively (v = -r w).
//   fallen (optional `lean_stop`, rad in (0, pi/2)): when |lean| reaches it (a zero crossing) the
//     bicycle lies on its side: lean stays at +-lean_stop, every rate is zero and nothing moves
//     again (a mode that never ends; the rolling constraints no longer hold on the ground).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "blocks/plants/bicycle_kinematics.h"
#include "framework/control/steady_turn.h"
#include "framework/registry.h"

namespace rigflow {

class BicycleWhipple : public Block, public control::SteadyTurnPlant {
 public:
  enum State { kX, kY, kYaw, kLean, kSteer, kRearWheelAngle, kFrontWheelAngle, kLeanRate, kSteerRate, kRearWheelRate };

  BicycleWhipple(const BicycleParameters& parameters, const Eigen::Matrix<double, 10, 1>& initial_state,
                 double lean_stop = std::numeric_limits<double>::infinity());
  std::string type_name() const override { return "bicycle_whipple"; }
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;
  std::string initial_state_problem(const Eigen::VectorXd& x0) const override;

  const BicycleDynamics& dynamics() const { return dynamics_; }
  // The initial state for a given posture and forward speed (wheel rate -speed / r_R).
  static Eigen::Matrix<double, 10, 1> state_for(const BicycleParameters& parameters, double lean, double steer,
                                                    double lean_rate, double steer_rate, double speed);

  // control::SteadyTurnPlant
  double turn_radius(double lean, double steer) const override;
  Eigen::VectorXd steady_state(double lean, double steer, double speed) const override;
  double forward_speed_of_wheel_rate(double wheel_rate) const override;
  std::array<int, 4> posture_states() const override { return {kLean, kSteer, kLeanRate, kSteerRate}; }
  std::array<int, 2> posture_inputs() const override { return {0, 1}; }

 private:
  enum Mode { kUpright = 0, kFallen = 1 };
  bool fallen(const Context& context) const { return has_stop() && context.modes()[0] == kFallen; }
  bool has_stop() const { return std::isfinite(lean_stop_); }
  // Onto the ground on the side of `lean`: lean at the stop, every rate zero.
  void fall(double* x) const;

  BicycleDynamics dynamics_;
  double lean_stop_;
};

void register_bicycle_whipple(BlockRegistry& registry);

}  // namespace rigflow
