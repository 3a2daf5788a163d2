#include "blocks/control/estimator_plant.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "framework/control/c2d.h"
#include "framework/control/linearize.h"
#include "framework/control/steady_turn.h"
#include "framework/control/trim.h"

namespace rigflow {

namespace {

// Appends a state b_j with b_j' = 0 per listed row of C (estimator_model.h); its operating value is 0.
void augment_bias_states(const std::vector<int>& rows, EstimatorModel& model, Eigen::VectorXd& x_op) {
  if (rows.empty()) return;
  const Eigen::Index n = model.A.rows(), nb = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + nb, n + nb), B = Eigen::MatrixXd::Zero(n + nb, model.B.cols());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(model.C.rows(), n + nb);
  A.topLeftCorner(n, n) = model.A;
  B.topRows(n) = model.B;
  C.leftCols(n) = model.C;
  for (Eigen::Index j = 0; j < nb; ++j) C(rows[j], n + j) = 1.0;
  model.A = A;
  model.B = B;
  model.C = C;
  x_op.conservativeResize(n + nb);
  x_op.tail(nb).setZero();
}

// The steady-turn route (estimator_plant.h): `fix` names only kTurnRadius and kTurnSpeed.
constexpr const char* kTurnRadius = "turn_radius";
constexpr const char* kTurnSpeed = "forward_speed";

bool asks_for_a_turn(const EstimatorModelSettings& s) {
  for (const auto& [name, value] : s.fix)
    if (name == kTurnRadius || name == kTurnSpeed) return true;
  return false;
}

struct TurnRequest {
  double radius = NAN, speed = NAN;
};

// The radius and speed `fix` names; throws when anything else is fixed or either is bad.
TurnRequest read_turn(const EstimatorModelSettings& s) {
  TurnRequest turn;
  for (const auto& [key, value] : s.fix) {
    if (key == kTurnRadius) turn.radius = value;
    else if (key == kTurnSpeed) turn.speed = value;
    else
      throw std::invalid_argument("'fix': '" + key + "' cannot be fixed with '" + kTurnRadius + "' and '" +
                                  kTurnSpeed + "' (a turn fixes the whole posture)");
  }
  if (std::isnan(turn.radius) || std::isnan(turn.speed))
    throw std::invalid_argument(std::string("'fix': a turn needs both '") + kTurnRadius + "' and '" + kTurnSpeed + "'");
  if (!(std::abs(turn.radius) > 0) || !std::isfinite(turn.radius))
    throw std::invalid_argument(std::string("'fix': '") + kTurnRadius + "' must be non-zero and finite");
  if (!(turn.speed > 0) || !std::isfinite(turn.speed))
    throw std::invalid_argument(std::string("'fix': '") + kTurnSpeed + "' must be positive");
  return turn;
}

// The lean-steer subsystem linearised at the optimal-posture turn, as bicycle_turn_lqr designs
// on it: x = [lean, steer, lean rate, steer rate], u = [lean torque, steer torque].
OperatingModel linearise_at_turn(const Block& plant, const EstimatorModelSettings& s, int input_width) {
  const std::string name = "plant '" + s.plant + "'";
  const TurnRequest request = read_turn(s);
  if (s.x_op.size() > 0 || s.u_op.size() > 0)
    throw std::invalid_argument(std::string(s.x_op.size() > 0 ? "'x_op'" : "'u_op'") +
                                ": a turn's operating point is its optimal posture, not given");
  control::steady_turn_plant(plant);  // throws, naming the block, if it has no steady turns
  if (s.C.cols() != 4)
    throw std::invalid_argument("'C' has " + std::to_string(s.C.cols()) + " columns but the turn model of " + name +
                                " has 4 states [lean, steer, lean rate, steer rate]");
  if (input_width != 2)
    throw std::invalid_argument("input 'u' has width " + std::to_string(input_width) + " but the turn model of " +
                                name + " has 2 inputs [lean torque, steer torque]");
  control::SteadyTurn turn;
  try {
    turn = control::optimal_posture_turn(plant, request.radius, request.speed);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument("no steady turn of " + name + ": " + e.what());
  }
  OperatingModel result;
  result.x_op = Eigen::Vector4d(turn.posture.lean, turn.posture.steer, 0, 0);
  result.u_op = Eigen::Vector2d(turn.posture.lean_torque, turn.posture.steer_torque);
  result.model.A = turn.a;
  result.model.B = turn.b;
  return result;
}

// C, D, the bias states and the discretisation, for either route.
void complete_model(const EstimatorModelSettings& s, OperatingModel& result) {
  EstimatorModel& model = result.model;
  model.C = s.C;
  model.D = s.D.size() > 0 ? s.D : Eigen::MatrixXd::Zero(s.C.rows(), model.B.cols());
  model.sample_period = s.sample_period;
  augment_bias_states(s.bias_on, model, result.x_op);
  if (s.sample_period > 0) {
    const control::StateSpaceModel zoh = control::c2d({model.A, model.B, {}, {}}, s.sample_period);
    model.A = zoh.A;
    model.B = zoh.B;
  }
}

}  // namespace

OperatingModel linearise_plant_for_estimator(const Block& plant, const EstimatorModelSettings& s, int input_width) {
  if (asks_for_a_turn(s)) {
    OperatingModel result = linearise_at_turn(plant, s, input_width);
    complete_model(s, result);
    return result;
  }
  const std::string name = "plant '" + s.plant + "'";
  const int n = plant.num_states();
  if (n == 0) throw std::invalid_argument("'plant': block '" + s.plant + "' has no continuous state");
  if (s.C.cols() != n)
    throw std::invalid_argument("'C' has " + std::to_string(s.C.cols()) + " columns but " + name + " has " +
                                std::to_string(n) + " states (C is p x n, n the plant's states)");
  int plant_inputs = 0;
  for (const auto& port : plant.inputs()) plant_inputs += port.width;
  if (input_width != plant_inputs)
    throw std::invalid_argument("input 'u' has width " + std::to_string(input_width) + " but " + name + " has " +
                                std::to_string(plant_inputs) + " inputs");
  OperatingModel result;
  result.x_op = s.x_op.size() > 0 ? s.x_op : Eigen::VectorXd::Zero(n);
  result.u_op = s.u_op.size() > 0 ? s.u_op : Eigen::VectorXd::Zero(plant_inputs);
  if (!s.fix.empty()) {
    try {
      const control::TrimResult trim = control::trim_block(plant, s.fix, result.x_op, result.u_op);
      result.x_op = trim.x;
      result.u_op = trim.u;
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument("trimming " + name + " failed: " + e.what());
    }
  }
  const control::LinearModel linear = control::linearize_block(plant, result.x_op, result.u_op);
  result.model.A = linear.A;
  result.model.B = linear.B;
  complete_model(s, result);
  return result;
}

std::vector<DesignDependency> estimator_design_dependencies(const EstimatorModelSettings& settings) {
  if (!settings.from_plant()) return {};
  return {{"plant", settings.plant}};
}

}  // namespace rigflow
