// Trimming with KINSOL on blocks with equilibria known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "framework/control/trim.h"

namespace rigflow::control {
namespace {

// A damped pendulum driven by a torque:
//   angle' = rate,  rate' = -(g / l) sin(angle) - c rate + torque / (m l^2);  outputs the state.
// Equilibrium: rate = 0, torque = m g l sin(angle).
class TorquePendulum : public Block {
 public:
  static constexpr double g = 9.81, l = 0.8, m = 1.7, c = 0.4;
  TorquePendulum() {
    declare_input("torque", 1);
    declare_output("state", 2, Feedthrough::kNone);
    declare_continuous_state(Eigen::Vector2d(0.1, 0.0), {"angle", "rate"});
  }
  std::string type_name() const override { return "torque_pendulum"; }
  void calc_outputs(const Context& context) const override {
    context.output(0)[0] = context.state()[0];
    context.output(0)[1] = context.state()[1];
  }
  void calc_derivatives(const Context& context) const override {
    const double* x = context.state();
    context.derivative()[0] = x[1];
    context.derivative()[1] = -(g / l) * std::sin(x[0]) - c * x[1] + context.input(0)[0] / (m * l * l);
  }
};

// Two reactions in series fed at rate feed[0] (feed[1] unused by the dynamics):
//   a' = feed0 - k1 a^2,  b' = k1 a^2 - k2 b.  Equilibrium a = sqrt(feed0 / k1), b = feed0 / k2.
class Reactor : public Block {
 public:
  static constexpr double k1 = 2.5, k2 = 0.3;
  Reactor() {
    declare_input("feed", 2);
    declare_output("b", 1, Feedthrough::kNone);
    declare_continuous_state(Eigen::Vector2d(1.0, 1.0), {"a", "b"});
  }
  std::string type_name() const override { return "reactor"; }
  void calc_outputs(const Context& context) const override { context.output(0)[0] = context.state()[1]; }
  void calc_derivatives(const Context& context) const override {
    const double* x = context.state();
    context.derivative()[0] = context.input(0)[0] - k1 * x[0] * x[0];
    context.derivative()[1] = k1 * x[0] * x[0] - k2 * x[1];
  }
};

TEST(Trim, PendulumWithAngleFixedGivesTheHoldingTorque) {
  TorquePendulum block;
  const double angle = 0.6;
  const TrimResult result = trim_block(block, {{"angle", angle}}, Eigen::Vector2d(0.0, 1.0), Eigen::VectorXd::Zero(1));
  using P = TorquePendulum;
  EXPECT_NEAR(result.u[0], P::m * P::g * P::l * std::sin(angle), 1e-10);
  EXPECT_DOUBLE_EQ(result.x[0], angle);  // fixed values stay exactly as given
  EXPECT_NEAR(result.x[1], 0.0, 1e-12);
  EXPECT_LT(result.residual, 1e-10);
  EXPECT_GT(result.iterations, 0);
  EXPECT_NEAR(result.y[0], angle, 1e-15);
}

TEST(Trim, PendulumWithTorqueFixedGivesTheAngle) {
  TorquePendulum block;
  using P = TorquePendulum;
  const double torque = 0.5 * P::m * P::g * P::l;  // sin(angle) = 1/2
  const TrimResult result = trim_block(block, {{"torque", torque}}, Eigen::Vector2d(0.3, 0.0), Eigen::VectorXd::Zero(1));
  EXPECT_NEAR(result.x[0], std::asin(0.5), 1e-10);
  EXPECT_NEAR(result.x[1], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(result.u[0], torque);
}

TEST(Trim, ReactorWithAStateAndAnInputElementFixed) {
  Reactor block;
  using R = Reactor;
  // Fix b (so feed0 = k2 b) and the unused feed[1]; the unknowns are a and feed[0].
  const TrimResult result =
      trim_block(block, {{"b", 4.0}, {"feed[1]", 7.0}}, Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(0.1, 0.0));
  EXPECT_NEAR(result.u[0], R::k2 * 4.0, 1e-10);
  EXPECT_NEAR(result.x[0], std::sqrt(R::k2 * 4.0 / R::k1), 1e-10);
  EXPECT_DOUBLE_EQ(result.u[1], 7.0);
  EXPECT_NEAR(result.y[0], 4.0, 1e-15);
}

std::string message_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Trim, ExplainsHowManyValuesToFix) {
  Reactor block;
  const std::string message =
      message_of([&] { trim_block(block, {{"b", 4.0}}, Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 0)); });
  EXPECT_NE(message.find("fix exactly 2"), std::string::npos) << message;
  EXPECT_NE(message.find("(got 1)"), std::string::npos) << message;
}

TEST(Trim, RejectsUnknownAndAmbiguousNames) {
  Reactor block;
  const Eigen::Vector2d guess(1, 1);
  std::string message = message_of([&] { trim_block(block, {{"c", 1.0}, {"feed[1]", 0.0}}, guess, guess); });
  EXPECT_NE(message.find("no state or input called 'c'"), std::string::npos) << message;
  EXPECT_NE(message.find("a, b, feed"), std::string::npos) << message;
  message = message_of([&] { trim_block(block, {{"feed", 1.0}, {"a", 0.0}}, guess, guess); });
  EXPECT_NE(message.find("feed[i]"), std::string::npos) << message;  // width-2 port needs an index
  message = message_of([&] { trim_block(block, {{"feed[2]", 1.0}, {"a", 0.0}}, guess, guess); });
  EXPECT_NE(message.find("width 2"), std::string::npos) << message;
  message = message_of([&] { trim_block(block, {{"a", 1.0}, {"a", 0.0}}, guess, guess); });
  EXPECT_NE(message.find("fixed twice"), std::string::npos) << message;
}

TEST(Trim, ReportsWhenThereIsNoEquilibrium) {
  TorquePendulum block;
  using P = TorquePendulum;
  // More torque than gravity can ever balance: sin(angle) would have to be 2.
  const std::string message = message_of([&] {
    trim_block(block, {{"torque", 2.0 * P::m * P::g * P::l}}, Eigen::Vector2d(0.3, 0.0), Eigen::VectorXd::Zero(1));
  });
  EXPECT_NE(message.find("KINSOL did not find an equilibrium"), std::string::npos) << message;
}

}  // namespace
}  // namespace rigflow::control
