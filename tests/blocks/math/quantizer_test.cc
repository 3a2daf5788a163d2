// The quantizer: exact levels for round and floor, the frozen level, and simulations whose level
// changes happen at the analytic times (a ramp through floor levels, a sine through round levels).
#include "blocks/math/quantizer.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

Eigen::VectorXd quantised(Quantizer::Rounding rounding, double q, const Eigen::VectorXd& u) {
  Quantizer block(q, rounding);
  block.resolve_widths({static_cast<int>(u.size())});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, u);
  evaluator.update_modes();
  return evaluator.output(0);
}

TEST(Quantizer, RoundsToTheNearestLevel) {
  // By hand: u/q = -2.6, -0.5 (a tie, away from zero), 0.4, 1.48, 1.5 (a tie), 2.
  EXPECT_EQ(quantised(Quantizer::Rounding::kRound, 0.5, vec({-1.3, -0.25, 0.2, 0.74, 0.75, 1.0})),
            vec({-1.5, -0.5, 0.0, 0.5, 1.0, 1.0}));
}

TEST(Quantizer, FloorsToTheLevelBelow) {
  // u/q = -0.4, 0, 1 (on an edge: the upper level), 2.4, -1.
  EXPECT_EQ(quantised(Quantizer::Rounding::kFloor, 0.25, vec({-0.1, 0.0, 0.25, 0.6, -0.25})),
            vec({-0.25, 0.0, 0.25, 0.5, -0.25}));
}

TEST(Quantizer, OutputFollowsTheFrozenLevel) {
  Quantizer block(0.25, Quantizer::Rounding::kFloor);
  block.resolve_widths({1});
  ASSERT_EQ(block.num_modes(), 1);
  ASSERT_EQ(block.num_zero_crossings(), 2);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.3}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 1);
  const Eigen::VectorXd inside = evaluator.zero_crossings();
  EXPECT_GT(inside[0], 0.0);  // above the level's lower edge 0.25
  EXPECT_LT(inside[1], 0.0);  // below its upper edge 0.5
  evaluator.set_input(0, vec({0.6}));
  EXPECT_EQ(evaluator.output(0)[0], 0.25);  // until the event
  EXPECT_GT(evaluator.zero_crossings()[1], 0.0);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 0.5);
  // On the new level's lower edge exactly: inside, never an exact zero.
  evaluator.set_input(0, vec({0.5}));
  EXPECT_EQ(evaluator.zero_crossings()[0], 1.0);
}

// The integral of 0.25 floor(s / 0.25) over [0, t]: whole steps k (0, q, 2q, ...) plus the part.
double integral_of_floor_ramp(double t) {
  const double q = 0.25;
  const double k = std::floor(t / q);
  return q * q * k * (k - 1) / 2 + q * k * (t - k * q);
}

TEST(Quantizer, FloorLevelsOfARampInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: floor_ramp
blocks:
  drive: {type: ramp, slope: 1}
  q:     {type: quantizer, interval: 0.25, mode: floor}
  area:  {type: integrator, x0: 0}
wires:
  - drive.out -> q.in
  - q.out -> area.in
log: [q.out, area.out]
simulation:
  t_end: 1.9
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75}, 1e-9);
  const auto area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r)
    EXPECT_NEAR(area[r], integral_of_floor_ramp(table.times()[r]), 1e-8) << "t = " << table.times()[r];
}

TEST(Quantizer, RoundLevelsOfASineInASimulation) {
  // sin t through levels of 0.5 changes level where |sin t| = 0.25 or 0.75.
  auto compiled = compile_text(R"(
rigflow: 1
name: round_sine
blocks:
  drive: {type: sine, frequency: 1/(2*pi)}
  q:     {type: quantizer, interval: 0.5}
wires:
  - drive.out -> q.in
log: [drive.out, q.out]
simulation:
  t_end: 6.2
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  const double a = std::asin(0.25), b = std::asin(0.75);
  expect_events_near(events, {a, b, M_PI - b, M_PI - a, M_PI + a, M_PI + b, 2 * M_PI - b, 2 * M_PI - a}, 1e-9);
  const auto q = table.series("q.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_EQ(q[r], 0.5 * std::round(std::sin(t) / 0.5)) << "t = " << t;
  }
}

TEST(Quantizer, NonPositiveIntervalIsAnError) {
  const std::string error = load_error("rigflow: 1\nname: bad\nblocks:\n  q: {type: quantizer, interval: 0}\n");
  EXPECT_EQ(error.rfind("test.yaml:4:34: error: block 'q': 'interval' must be positive", 0), 0u) << error;
  const std::string mode = load_error("rigflow: 1\nname: bad\nblocks:\n  q: {type: quantizer, interval: 1, mode: ceil}\n");
  EXPECT_NE(mode.find("'mode' must be round or floor, got 'ceil'"), std::string::npos) << mode;
  EXPECT_THROW(Quantizer(-1.0, Quantizer::Rounding::kRound), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
