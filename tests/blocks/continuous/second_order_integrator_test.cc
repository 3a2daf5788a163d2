// second_order_integrator: its equations, its collision law, resting instead of Zeno chattering,
// and its lift-off, each against hand-derived values or closed-form solutions.
#include "blocks/continuous/second_order_integrator.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(SecondOrderIntegrator, DeclaresStatesPortsAndNoFeedthrough) {
  SecondOrderIntegrator block(1.5, -2.0);
  ASSERT_EQ(block.num_states(), 2);
  EXPECT_EQ(block.initial_state()[0], 1.5);
  EXPECT_EQ(block.initial_state()[1], -2.0);
  EXPECT_EQ(block.state_names(), (std::vector<std::string>{"x", "v"}));
  ASSERT_EQ(block.outputs().size(), 2u);
  EXPECT_EQ(block.output_index("x"), 0);
  EXPECT_EQ(block.output_index("v"), 1);
  EXPECT_EQ(block.input_index("a"), 0);
  // Neither output depends on the acceleration at the same instant (that is what lets a
  // feedback a = f(x, v) be wired without an algebraic loop).
  EXPECT_FALSE(block.has_direct_feedthrough(0, 0));
  EXPECT_FALSE(block.has_direct_feedthrough(1, 0));
  EXPECT_EQ(block.num_zero_crossings(), 0);  // no floor, no events
  EXPECT_EQ(block.num_modes(), 0);
}

TEST(SecondOrderIntegrator, DerivativesAreVelocityAndAcceleration) {
  SecondOrderIntegrator block(0.0, 0.0);
  BlockEvaluator evaluator(block);
  evaluator.set_state((Eigen::VectorXd(2) << 0.3, -1.25).finished());
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 4.5));
  const Eigen::VectorXd derivative = evaluator.derivatives();
  EXPECT_EQ(derivative[0], -1.25);
  EXPECT_EQ(derivative[1], 4.5);
  EXPECT_EQ(evaluator.output(0)[0], 0.3);
  EXPECT_EQ(evaluator.output(1)[0], -1.25);
}

TEST(SecondOrderIntegrator, RejectsBadParameters) {
  EXPECT_THROW(SecondOrderIntegrator(0.0, 0.0, 0.0, 1.5), std::invalid_argument);
  EXPECT_THROW(SecondOrderIntegrator(0.0, 0.0, 0.0, -0.1), std::invalid_argument);
  EXPECT_THROW(SecondOrderIntegrator(-1.0, 0.0, 0.0, 0.5), std::invalid_argument);  // starts below the floor
  EXPECT_THROW(SecondOrderIntegrator(0.0, 0.0, 0.0, 0.5, -1.0), std::invalid_argument);
  EXPECT_NO_THROW(SecondOrderIntegrator(0.0, 0.0, 0.0, 0.0));
  EXPECT_NO_THROW(SecondOrderIntegrator(0.0, 0.0, 0.0, 1.0));
}

TEST(SecondOrderIntegrator, ImpactPutsTheMassOnTheFloorAndReversesScaledVelocity) {
  SecondOrderIntegrator block(1.0, 0.0, /*lower=*/0.2, /*restitution=*/0.75);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, -9.81));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 0);  // flying
  EXPECT_DOUBLE_EQ(evaluator.zero_crossings()[0], 0.8);  // height above the floor
  // CVODE stops a hair past the floor, moving down at 4 m/s.
  evaluator.set_state((Eigen::VectorXd(2) << 0.2 - 1e-12, -4.0).finished());
  EXPECT_LT(evaluator.zero_crossings()[0], 0.0);
  evaluator.fire_zero_crossing(0, -1);
  EXPECT_EQ(evaluator.state()[0], 0.2);
  EXPECT_DOUBLE_EQ(evaluator.state()[1], 3.0);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 0);  // a 3 m/s rebound: still flying
  EXPECT_DOUBLE_EQ(evaluator.state()[1], 3.0);  // and not reflected a second time
}

TEST(SecondOrderIntegrator, SlowReboundComesToRestAndLiftsOffWhenPushedUp) {
  SecondOrderIntegrator block(0.0, 0.0, 0.0, 0.5, /*rest_speed=*/0.01);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, -9.81));
  evaluator.set_state((Eigen::VectorXd(2) << 0.0, -0.015).finished());
  evaluator.update_modes();
  evaluator.fire_zero_crossing(0, -1);  // rebound 0.0075 m/s < 0.01 m/s
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 1);  // resting
  EXPECT_EQ(evaluator.state()[0], 0.0);
  EXPECT_EQ(evaluator.state()[1], 0.0);
  EXPECT_EQ(evaluator.derivatives(), Eigen::VectorXd::Zero(2));
  EXPECT_EQ(evaluator.zero_crossings()[0], -9.81);  // resting: watches the acceleration
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 2.0));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 0);  // lifted off
  EXPECT_EQ(evaluator.derivatives()[1], 2.0);
}

// A ball resting on the floor under gravity until a step turns the acceleration to +2 at
// t = 1 s; then x = (t - 1)^2 exactly.
TEST(SecondOrderIntegrator, RestsUnderGravityThenLiftsOffAtTheStep) {
  const ResultTable table = simulate_text(R"(
rigflow: 1
blocks:
  push: {type: step, time: 1, before: -9.81, after: 2}
  mass: {type: second_order_integrator, x0: 0, v0: 0, lower: 0, restitution: 0.5}
wires: [push.out -> mass.a]
log: [mass.x, mass.v]
simulation: {t_end: 3, dt_out: 0.05, solver: {rtol: 1e-10, atol: 1e-12}}
)");
  const auto x = table.series("mass.x[0]");
  const auto v = table.series("mass.v[0]");
  ASSERT_EQ(table.rows(), 61);
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const double exact_x = t < 1 ? 0.0 : (t - 1) * (t - 1);
    const double exact_v = t < 1 ? 0.0 : 2 * (t - 1);
    EXPECT_NEAR(x[r], exact_x, 1e-8) << "t = " << t;
    EXPECT_NEAR(v[r], exact_v, 1e-8) << "t = " << t;
  }
}

// The rebound speeds form a geometric series e^k v1, so with rest_speed the bouncing stops at
// the first impact whose rebound is slower than rest_speed, at a time known in closed form.
TEST(SecondOrderIntegrator, ZenoBouncingEndsAtTheAnalyticRestTime) {
  const double g = 9.81, h = 2.0, e = 0.5, rest_speed = 0.05;
  auto compiled = compile_text(R"(
rigflow: 1
blocks:
  gravity: {type: constant, value: -9.81}
  ball: {type: second_order_integrator, x0: 2, lower: 0, restitution: 0.5, rest_speed: 0.05}
wires: [gravity.out -> ball.a]
log: [ball.x, ball.v]
simulation: {t_end: 6, dt_out: 0.5, solver: {rtol: 1e-10, atol: 1e-12}}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  double t = std::sqrt(2 * h / g), impact_speed = std::sqrt(2 * g * h);
  int impacts = 1;
  while (e * impact_speed >= rest_speed) {
    t += 2 * e * impact_speed / g;
    impact_speed *= e;
    ++impacts;
  }
  ASSERT_EQ(static_cast<int>(events.size()), impacts);
  EXPECT_NEAR(events.back(), t, 1e-8);
  EXPECT_EQ(table.series("ball.x[0]").back(), 0.0);  // exactly on the floor
  EXPECT_EQ(table.series("ball.v[0]").back(), 0.0);
}

// A fixed-step run only notices the impact at the end of a step; the mass must still not
// sink through the floor.
TEST(SecondOrderIntegrator, FixedStepRunStaysAboveTheFloor) {
  auto compiled = compile_text(R"(
rigflow: 1
blocks:
  gravity: {type: constant, value: -9.81}
  ball: {type: second_order_integrator, x0: 1, lower: 0, restitution: 0.8}
wires: [gravity.out -> ball.a]
log: [ball.x]
simulation: {t_end: 3, dt_out: 0.01, solver: {method: rk4, step: 1e-3}}
)");
  const ResultTable table = simulate(*compiled);
  for (double x : table.series("ball.x[0]")) EXPECT_GE(x, 0.0);
  // First impact at sqrt(2/g) = 0.4515 s: the ball is back up by 0.5 s.
  EXPECT_GT(table.value(50, 0), 0.0);
}

}  // namespace
}  // namespace rigflow::testing
