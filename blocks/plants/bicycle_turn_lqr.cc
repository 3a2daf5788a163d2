#include "blocks/plants/bicycle_turn_lqr.h"

#include <cmath>
#include <stdexcept>

#include "framework/block_evaluator.h"
#include "framework/control/care.h"
#include "framework/control/steady_turn.h"
#include "framework/diagram.h"

namespace rigflow {

BicycleTurnLqr::BicycleTurnLqr(std::string plant, double speed, double radius, bool at_turn, const Eigen::Matrix4d& q,
                               const Eigen::Matrix2d& r)
    : plant_(std::move(plant)), speed_(speed), radius_(radius), at_turn_(at_turn), q_(q), r_(r) {
  if (plant_.empty()) throw std::invalid_argument("'plant' must name a bicycle block");
  if (!(speed_ > 0)) throw std::invalid_argument("'speed' must be positive");
  if (at_turn_ && !(radius_ != 0 && std::isfinite(radius_)))
    throw std::invalid_argument("'radius' must be a non-zero number");
  declare_input("x", 4);
  declare_output("u", 2, Feedthrough::kAll);
  declare_output("lean_torque", 1, Feedthrough::kAll);
  declare_output("steer_torque", 1, Feedthrough::kAll);
  gain_ = declare_parameter("K", Eigen::VectorXd::Zero(8));
  x0_ = declare_parameter("x0", Eigen::VectorXd::Zero(4));
  u0_ = declare_parameter("u0", Eigen::VectorXd::Zero(2));
}

std::shared_ptr<const DesignResult> BicycleTurnLqr::design(DesignContext& context) const {
  const Block& plant = context.dependency(0);
  const control::SteadyTurnPlant& turn_plant = control::steady_turn_plant(plant);
  Eigen::Matrix4d a;
  Eigen::Matrix<double, 4, 2> b;
  Eigen::Vector4d x0 = Eigen::Vector4d::Zero();
  Eigen::Vector2d u0 = Eigen::Vector2d::Zero();
  if (at_turn_) {
    control::SteadyTurn turn;
    try {
      turn = control::optimal_posture_turn(plant, radius_, speed_);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("no steady turn: ") + e.what());
    }
    x0 << turn.posture.lean, turn.posture.steer, 0, 0;
    u0 << turn.posture.lean_torque, turn.posture.steer_torque;
    a = turn.a;
    b = turn.b;
  } else {
    const Eigen::VectorXd inputs = Eigen::VectorXd::Zero(BlockEvaluator(plant).total_input_width());
    control::linearize_posture(plant, turn_plant.steady_state(0, 0, speed_), inputs, &a, &b);
  }
  auto result = std::make_shared<StateFeedbackDesign>();
  result->A = a;
  result->B = b;
  result->K = control::lqr_gain(a, b, q_, r_);
  result->x0 = x0;
  result->u0 = u0;
  result->designed = true;
  context.set_parameter(gain_, row_major(result->K));
  context.set_parameter(x0_, result->x0);
  context.set_parameter(u0_, result->u0);
  return result;
}

void BicycleTurnLqr::calc_outputs(const Context& context) const {
  const Eigen::Map<const Eigen::Vector4d> x(context.input(0));
  const Eigen::Map<const Eigen::Matrix<double, 2, 4, Eigen::RowMajor>> gain(context.parameter(gain_));
  const Eigen::Map<const Eigen::Vector4d> x0(context.parameter(x0_));
  const Eigen::Map<const Eigen::Vector2d> u0(context.parameter(u0_));
  const Eigen::Vector2d u = u0 - gain * (x - x0);
  context.output(0)[0] = u[0];
  context.output(0)[1] = u[1];
  context.output(1)[0] = u[0];
  context.output(2)[0] = u[1];
}

namespace {

template <int n>
Eigen::Matrix<double, n, n> weight(const BlockParameters& p, const std::string& key) {
  const Eigen::MatrixXd m = p.matrix(key, Eigen::MatrixXd::Ones(1, n));
  if (m.rows() == 1 && m.cols() == n) return m.row(0).transpose().asDiagonal();
  if (m.rows() == n && m.cols() == n) return m;
  p.fail(key, "'" + key + "' must have " + std::to_string(n) + " values or be " + std::to_string(n) + "x" +
                  std::to_string(n));
}

}  // namespace

void register_bicycle_turn_lqr(BlockRegistry& registry) {
  registry.add({"bicycle_turn_lqr", "control",
                "LQ regulator for a bicycle's lean and steer, designed at build time at the optimal-posture "
                "steady turn or at straight running.",
                {{"x", "4", "[lean, steer, lean rate, steer rate] of the plant"}},
                {{"u", "2", "[lean torque, steer torque]"}, {"lean_torque", "1", "N m"}, {"steer_torque", "1", "N m"}},
                {{"plant", "string", "", "name of the bicycle_whipple block", "none"},
                 {"speed", "number", "", "forward speed of the design, m/s", "m/s"},
                 {"radius", "number", "5", "turn radius, m (positive turns right); design: turn only", "m"},
                 {"design", "one of: turn, straight", "turn", "turn: the optimal-posture steady turn; straight: upright straight running", "none"},
                 {"Q", "vector or matrix", "[1, 1, 1, 1]", "state weight (diagonal or 4x4)", "any"},
                 {"R", "vector or matrix", "[1, 1]", "input weight (diagonal or 2x2)", "any"}},
                "K = R^-1 B^T P at the design point (x0, u0); u = u0 - K (x - x0)"},
               [](const BlockParameters& p) {
                 const std::string design = p.text("design", "turn");
                 if (design != "turn" && design != "straight") p.fail("design", "'design' must be turn or straight");
                 return std::make_unique<BicycleTurnLqr>(p.text("plant"), p.number("speed"), p.number("radius", 5.0),
                                                         design == "turn", weight<4>(p, "Q"), weight<2>(p, "R"));
               });
}

}  // namespace rigflow
