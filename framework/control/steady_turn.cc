#include "framework/control/steady_turn.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "framework/block_evaluator.h"

namespace rigflow::control {
namespace {

// Finds a root of f in [low, high] (f(low), f(high) of opposite signs) by the Illinois variant of
// regula falsi, which keeps the bracket and converges superlinearly.
template <class Function>
double refine_root(Function f, double low, double high, double tolerance) {
  double f_low = f(low), f_high = f(high);
  int side = 0;
  for (int iteration = 0; iteration < 200 && std::abs(high - low) > tolerance; ++iteration) {
    double middle = (low * f_high - high * f_low) / (f_high - f_low);
    if (!(middle > std::min(low, high) && middle < std::max(low, high))) middle = 0.5 * (low + high);
    const double f_middle = f(middle);
    if (f_middle == 0.0) return middle;
    if ((f_middle > 0) == (f_high > 0)) {
      high = middle;
      f_high = f_middle;
      if (side == -1) f_low *= 0.5;
      side = -1;
    } else {
      low = middle;
      f_low = f_middle;
      if (side == +1) f_high *= 0.5;
      side = +1;
    }
  }
  return std::abs(f_low) < std::abs(f_high) ? low : high;
}

// d(derivatives)/d(state[index]) by fourth-order central differences.
Eigen::VectorXd state_sensitivity(BlockEvaluator& evaluator, const Eigen::VectorXd& x, int index) {
  const double h = 1e-4 * std::max(1.0, std::abs(x[index]));
  static constexpr double kOffsets[4] = {-2, -1, 1, 2}, kWeights[4] = {1, -8, 8, -1};
  Eigen::VectorXd result = Eigen::VectorXd::Zero(x.size());
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd moved = x;
    moved[index] += kOffsets[k] * h;
    evaluator.set_state(moved);
    result += kWeights[k] / (12.0 * h) * evaluator.derivatives();
  }
  evaluator.set_state(x);
  return result;
}

}  // namespace

const SteadyTurnPlant& steady_turn_plant(const Block& block) {
  const auto* plant = dynamic_cast<const SteadyTurnPlant*>(&block);
  if (!plant)
    throw std::invalid_argument("block '" + block.name() + "' (" + block.type_name() +
                                ") has no steady turns (try a bicycle_whipple block)");
  return *plant;
}

double steer_for_radius(const Block& block, double radius, double lean) {
  const SteadyTurnPlant& plant = steady_turn_plant(block);
  if (!(std::abs(radius) > 0) || std::isnan(radius)) throw std::invalid_argument("the radius must be non-zero");
  // Work with the curvature, which is smooth (and zero) through straight running.
  const double target = 1.0 / radius;
  auto error = [&](double steer) { return 1.0 / plant.turn_radius(lean, steer) - target; };
  const double direction = radius > 0 ? 1.0 : -1.0, step = M_PI / 360;
  double previous = 0.0, f_previous = error(0.0);
  if (f_previous == 0.0) return 0.0;
  for (double steer = step; steer < 80 * M_PI / 180; steer += step) {
    const double f = error(direction * steer);
    if (std::isnan(f)) break;
    if ((f > 0) != (f_previous > 0)) return refine_root(error, previous, direction * steer, 1e-14);
    previous = direction * steer;
    f_previous = f;
  }
  throw std::runtime_error("no steer angle gives a turn of radius " + std::to_string(radius) + " m at lean " +
                           std::to_string(lean) + " rad");
}

TurnPosture hold_posture(const Block& block, double radius, double lean, double speed) {
  const SteadyTurnPlant& plant = steady_turn_plant(block);
  TurnPosture posture;
  posture.lean = lean;
  posture.steer = steer_for_radius(block, radius, lean);
  BlockEvaluator evaluator(block);
  evaluator.set_state(plant.steady_state(lean, posture.steer, speed));
  const std::array<int, 4> states = plant.posture_states();
  const std::array<int, 2> inputs = plant.posture_inputs();
  // The lean and steer accelerations are affine in the two torques: one evaluation per torque.
  auto accelerations = [&](double lean_torque, double steer_torque) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(evaluator.total_input_width());
    u[inputs[0]] = lean_torque;
    u[inputs[1]] = steer_torque;
    evaluator.set_inputs(u);
    const Eigen::VectorXd dx = evaluator.derivatives();
    return Eigen::Vector2d(dx[states[2]], dx[states[3]]);
  };
  const Eigen::Vector2d free = accelerations(0, 0);
  Eigen::Matrix2d influence;
  influence.col(0) = accelerations(1, 0) - free;
  influence.col(1) = accelerations(0, 1) - free;
  const Eigen::Vector2d torques = influence.fullPivLu().solve(-free);
  posture.lean_torque = torques[0];
  posture.steer_torque = torques[1];
  return posture;
}

std::vector<TurnPosture> sweep_postures(const Block& block, double radius, double speed,
                                        const std::vector<double>& leans) {
  std::vector<TurnPosture> result;
  for (double lean : leans) result.push_back(hold_posture(block, radius, lean, speed));
  return result;
}

void linearize_posture(const Block& block, const Eigen::VectorXd& state, const Eigen::VectorXd& inputs,
                       Eigen::Matrix4d* a, Eigen::Matrix<double, 4, 2>* b) {
  const SteadyTurnPlant& plant = steady_turn_plant(block);
  BlockEvaluator evaluator(block);
  const std::array<int, 4> states = plant.posture_states();
  const std::array<int, 2> input_indices = plant.posture_inputs();
  evaluator.set_state(state);
  evaluator.set_inputs(inputs);
  const Eigen::VectorXd at_point = evaluator.derivatives();
  for (int j = 0; j < 4; ++j) {
    const Eigen::VectorXd column = state_sensitivity(evaluator, state, states[j]);
    for (int i = 0; i < 4; ++i) (*a)(i, j) = column[states[i]];
  }
  for (int j = 0; j < 2; ++j) {  // the derivatives are affine in the torques
    Eigen::VectorXd u = inputs;
    u[input_indices[j]] += 1.0;
    evaluator.set_inputs(u);
    const Eigen::VectorXd moved = evaluator.derivatives();
    for (int i = 0; i < 4; ++i) (*b)(i, j) = moved[states[i]] - at_point[states[i]];
  }
}

SteadyTurn optimal_posture_turn(const Block& block, double radius, double speed, const SteadyTurnOptions& options) {
  const SteadyTurnPlant& plant = steady_turn_plant(block);
  if (!(options.lean_step > 0)) throw std::invalid_argument("the lean step must be positive");
  SteadyTurn turn;
  turn.radius = radius;
  turn.speed = speed;
  // Fig. 2: from lean 0, step the lean (into the turn) until the lean torque changes sign.
  const double direction = radius > 0 ? 1.0 : -1.0;
  auto lean_torque = [&](double lean) { return hold_posture(block, radius, lean, speed).lean_torque; };
  double previous = 0.0, torque_previous = lean_torque(0.0), found = std::nan("");
  for (int step = 1; step * options.lean_step <= options.lean_limit; ++step) {
    const double lean = direction * step * options.lean_step, torque = lean_torque(lean);
    turn.lean_steps = step;
    if ((torque > 0) != (torque_previous > 0)) {
      found = refine_root(lean_torque, previous, lean, options.lean_tolerance);
      break;
    }
    previous = lean;
    torque_previous = torque;
  }
  if (std::isnan(found))
    throw std::runtime_error("the lean torque does not change sign up to a lean of " +
                             std::to_string(options.lean_limit) + " rad");
  turn.posture = hold_posture(block, radius, found, speed);
  turn.state = plant.steady_state(turn.posture.lean, turn.posture.steer, speed);

  // Step 3: the linearisation about the turn, on the lean-steer subsystem.
  turn.inputs = Eigen::VectorXd::Zero(BlockEvaluator(block).total_input_width());
  turn.inputs[plant.posture_inputs()[0]] = turn.posture.lean_torque;
  turn.inputs[plant.posture_inputs()[1]] = turn.posture.steer_torque;
  turn.yaw_rate = speed / plant.turn_radius(turn.posture.lean, turn.posture.steer);
  linearize_posture(block, turn.state, turn.inputs, &turn.a, &turn.b);
  return turn;
}

}  // namespace rigflow::control
