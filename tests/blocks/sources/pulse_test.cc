// The pulse and square blocks: levels by time, the mode counting edges, and a simulation whose
// located events and integral are compared with the edge times and areas worked out by hand.
#include "blocks/sources/pulse.h"

#include <algorithm>
#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

double pulse_output_at(const Pulse& block, double t) {
  BlockEvaluator evaluator(block);
  evaluator.set_time(t);
  evaluator.update_modes();
  return evaluator.output(0)[0];
}

TEST(Pulse, IsHighForTheWidthOfEachPeriodAfterTheDelay) {
  // period 2, width 0.5, delay 1: high on [1, 1.5), [3, 3.5), [5, 5.5), ...
  const auto block = Pulse::pulse(2.0, 0.5, 1.0, -1.0, 3.0);
  for (double t : {0.0, 0.99, 1.5, 2.9, 3.5, 4.99}) EXPECT_EQ(pulse_output_at(*block, t), -1.0) << "t = " << t;
  for (double t : {1.0, 1.49, 3.0, 3.25, 5.0, 201.2}) EXPECT_EQ(pulse_output_at(*block, t), 3.0) << "t = " << t;
}

TEST(Pulse, TheModeCountsTheEdgesAndTheCrossingPointsAtTheNext) {
  const auto block = Pulse::pulse(2.0, 0.5, 1.0, 0.0, 1.0);
  BlockEvaluator evaluator(*block);
  // Edges at 1, 1.5, 3, 3.5, 5, ...: at t = 3.2 three have passed and the next is at 3.5.
  evaluator.set_time(3.2);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 3);
  EXPECT_NEAR(evaluator.zero_crossings()[0], 3.2 - 3.5, 1e-15);
  // Exactly on an edge it counts as passed, so the crossing that brought it there is >= 0 no more.
  evaluator.set_time(3.5);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 4);
  EXPECT_EQ(evaluator.output(0)[0], 0.0);
}

TEST(Pulse, EdgesAreLocatedExactlyInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: pulse
blocks:
  u: {type: pulse, period: 0.3, width: 0.1, delay: 0.05, low: -1, high: 2}
  area: {type: integrator, x0: 0}
wires: [u.out -> area.in]
log: [u.out, area.out]
simulation:
  t_end: 1
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  // Rising edges at 0.05 + 0.3 k, falling ones 0.1 later, up to t = 1.
  expect_events_near(events, {0.05, 0.15, 0.35, 0.45, 0.65, 0.75, 0.95}, 1e-10);
  // The area: -1 everywhere plus 3 for each second spent high.
  const auto area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    double high_time = 0.0;
    for (double rise = 0.05; rise < t; rise += 0.3) high_time += std::min(t, rise + 0.1) - rise;
    EXPECT_NEAR(area[r], -t + 3.0 * high_time, 1e-9) << "t = " << t;
  }
}

TEST(Square, AlternatesBiasPlusAndMinusAmplitudeHighFirst) {
  const auto block = Pulse::square(2.0, 0.5, 1.0);  // period 0.5: high on [0, 0.25)
  for (double t : {0.0, 0.2, 0.5, 0.7}) EXPECT_EQ(pulse_output_at(*block, t), 1.5) << "t = " << t;
  for (double t : {0.25, 0.3, 0.75, 0.99}) EXPECT_EQ(pulse_output_at(*block, t), 0.5) << "t = " << t;
}

TEST(Square, HasZeroMeanOverWholePeriodsInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: square
blocks:
  u: {type: square, frequency: 4, amplitude: 2}
  area: {type: integrator, x0: 0}
wires: [u.out -> area.in]
log: [area.out]
simulation:
  t_end: 1
  dt_out: 0.125
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  // The last edge falls on t_end, and is located too.
  expect_events_near(events, {0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0}, 1e-10);
  // A triangle: 2 * 0.125 at each half period, back to 0 at each whole one.
  const auto area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r) EXPECT_NEAR(area[r], r % 2 == 1 ? 0.25 : 0.0, 1e-9) << r;
}

TEST(Pulse, RefusesAWidthOutsideThePeriod) {
  EXPECT_THROW(Pulse::pulse(1.0, 1.0, 0.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Pulse::pulse(1.0, 0.0, 0.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Pulse::pulse(0.0, 0.5, 0.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Pulse::pulse(1.0, 0.5, -1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Pulse::square(0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_NE(load_error("rigflow: 1\nname: p\nblocks:\n  u: {type: pulse, period: 1, width: 2}\n"), "");
}

}  // namespace
}  // namespace rigflow::testing
