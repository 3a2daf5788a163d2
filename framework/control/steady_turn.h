// Steady turns of a bicycle-like plant and their "optimal posture" (paper 002, Fig. 2):
//   step 1: for radius R and a lean angle, the steer angle that makes the rear contact point
//           move on a circle of radius R (kinematics only);
//   step 2: the lean and steer torques that hold that posture (lean and steer accelerations zero);
//   step 3: the lean angle at which the lean torque is zero, found by stepping the lean from 0
//           until the torque changes sign, then refined (bisection with secant steps) to 1e-9 rad;
//   then the linearisation about that steady turn: A (4x4), B (4x2) for
//   x = [lean, steer, lean rate, steer rate] relative to the turn, u = [lean torque, steer torque].
// The plant is any Block that also implements SteadyTurnPlant (e.g. bicycle_whipple).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "framework/block.h"

namespace rigflow::control {

// What steady-turn analysis needs to know of a plant besides its Block interface.
class SteadyTurnPlant {
 public:
  virtual ~SteadyTurnPlant() = default;
  // Signed radius of the rear contact point's circle at constant lean and steer, positive for a
  // positive yaw rate; infinite when the motion is straight.
  virtual double turn_radius(double lean, double steer) const = 0;
  // The continuous state of steady motion at this lean and steer and forward speed.
  virtual Eigen::VectorXd steady_state(double lean, double steer, double speed) const = 0;
  // The forward speed of steady motion with this rear wheel rate.
  virtual double forward_speed_of_wheel_rate(double wheel_rate) const = 0;
  // Indices, in the block's state, of lean, steer, lean rate and steer rate.
  virtual std::array<int, 4> posture_states() const = 0;
  // Indices, in the block's stacked inputs, of the lean torque and the steer torque.
  virtual std::array<int, 2> posture_inputs() const = 0;
};

struct TurnPosture {
  double lean = 0, steer = 0;
  double lean_torque = 0, steer_torque = 0;
};

struct SteadyTurn {
  double radius = 0, speed = 0;
  TurnPosture posture;          // the optimal posture: lean torque zero
  double yaw_rate = 0;
  Eigen::VectorXd state;        // the block's full state in the turn
  Eigen::VectorXd inputs;       // stacked inputs holding it
  Eigen::Matrix4d a;            // linearisation about the turn
  Eigen::Matrix<double, 4, 2> b;
  int lean_steps = 0;           // lean steps taken before the sign change
};

struct SteadyTurnOptions {
  double lean_step = 0.5 * 3.14159265358979323846 / 180;  // the sweep's step, rad
  double lean_limit = 1.2;                                 // give up beyond this lean, rad
  double lean_tolerance = 1e-9;                            // refinement, rad
};

// The plant interface of `block`; throws std::invalid_argument if it has none.
const SteadyTurnPlant& steady_turn_plant(const Block& block);

// Step 1. Throws std::runtime_error if no steer angle below 80 degrees gives the radius.
double steer_for_radius(const Block& block, double radius, double lean);
// Step 2: lean and steer torques holding the posture (lean, steer at `speed`) with the other inputs zero.
TurnPosture hold_posture(const Block& block, double radius, double lean, double speed);
// Steps 1-2 over a list of lean angles (Figs. 4 and 5 of the paper).
std::vector<TurnPosture> sweep_postures(const Block& block, double radius, double speed,
                                        const std::vector<double>& leans);
// The linearisation of the lean-steer subsystem about any state and inputs of the plant:
// x = [lean, steer, lean rate, steer rate], u = [lean torque, steer torque].
void linearize_posture(const Block& block, const Eigen::VectorXd& state, const Eigen::VectorXd& inputs,
                       Eigen::Matrix4d* a, Eigen::Matrix<double, 4, 2>* b);
// Steps 1-3 and the linearisation. Radius positive turns right (positive yaw rate). Throws
// std::runtime_error if the lean torque does not change sign up to options.lean_limit.
SteadyTurn optimal_posture_turn(const Block& block, double radius, double speed,
                                const SteadyTurnOptions& options = {});

}  // namespace rigflow::control
