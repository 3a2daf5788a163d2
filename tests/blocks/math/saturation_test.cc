// The saturation block: clipping per element, modes and zero crossings that switch exactly at
// the limits, the frozen-mode output, and a simulation whose corner times and integral are
// compared with the analytic ones.
#include "blocks/math/saturation.h"

#include <algorithm>
#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Saturation, ClipsWithScalarLimitsOfInheritedWidth) {
  Saturation block(vec({-0.5}), vec({0.5}));
  EXPECT_EQ(block.inputs()[0].width, kInheritedWidth);
  block.resolve_widths({3});
  ASSERT_EQ(block.num_modes(), 3);
  ASSERT_EQ(block.num_zero_crossings(), 6);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({-2.0, 0.25, 7.0}));
  evaluator.update_modes();
  const Eigen::VectorXd out = evaluator.output(0);
  EXPECT_EQ(out[0], -0.5);
  EXPECT_EQ(out[1], 0.25);
  EXPECT_EQ(out[2], 0.5);
  EXPECT_EQ(evaluator.modes()[0], Saturation::kBelow);
  EXPECT_EQ(evaluator.modes()[1], Saturation::kLinear);
  EXPECT_EQ(evaluator.modes()[2], Saturation::kAbove);
}

TEST(Saturation, VectorLimitsSetTheWidth) {
  Saturation block(vec({-1.0, 0.0}), vec({1.0, 2.0}));
  ASSERT_TRUE(block.widths_resolved());
  EXPECT_EQ(block.inputs()[0].width, 2);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({-3.0, 5.0}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0), vec({-1.0, 2.0}));
  evaluator.set_input(0, vec({0.5, 1.5}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0), vec({0.5, 1.5}));
  // A scalar limit next to a vector one applies to every element.
  Saturation mixed(vec({0.0}), vec({1.0, 2.0, 3.0}));
  EXPECT_EQ(mixed.inputs()[0].width, 3);
}

TEST(Saturation, HasDirectFeedthrough) {
  Saturation block(vec({-1.0}), vec({1.0}));
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
}

TEST(Saturation, ZeroCrossingsChangeSignWhereTheModeChanges) {
  Saturation block(vec({-1.0}), vec({2.0}));
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  auto at = [&](double input) {
    evaluator.set_input(0, vec({input}));
    evaluator.update_modes();
    return std::make_pair(evaluator.modes()[0], evaluator.zero_crossings());
  };
  const double tiny = 1e-9;
  auto [below, z_below] = at(-1.0 - tiny);
  auto [linear_low, z_linear_low] = at(-1.0 + tiny);
  auto [linear_high, z_linear_high] = at(2.0 - tiny);
  auto [above, z_above] = at(2.0 + tiny);
  EXPECT_EQ(below, Saturation::kBelow);
  EXPECT_EQ(linear_low, Saturation::kLinear);
  EXPECT_EQ(linear_high, Saturation::kLinear);
  EXPECT_EQ(above, Saturation::kAbove);
  // Crossing the lower limit flips z[0] only; crossing the upper limit flips z[1] only.
  EXPECT_LT(z_below[0], 0);
  EXPECT_GT(z_linear_low[0], 0);
  EXPECT_EQ(z_below[1] < 0, z_linear_low[1] < 0);
  EXPECT_LT(z_linear_high[1], 0);
  EXPECT_GT(z_above[1], 0);
  EXPECT_EQ(z_linear_high[0] > 0, z_above[0] > 0);
}

TEST(Saturation, OutputFollowsTheFrozenModeNotTheInput) {
  // While integrating, the mode is frozen: a linear mode passes an input past the limit through,
  // so the right-hand side stays smooth until the event moves the mode.
  Saturation block(vec({-1.0}), vec({1.0}));
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.0}));
  evaluator.update_modes();
  evaluator.set_input(0, vec({1.5}));
  EXPECT_EQ(evaluator.output(0)[0], 1.5);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 1.0);
  // and an above mode holds the limit while the input probes back below it
  evaluator.set_input(0, vec({0.9}));
  EXPECT_EQ(evaluator.output(0)[0], 1.0);
}

// Integral of clamp(sin s, -a, a) over [0, t], for a = 1/2 (corners at pi/6, 5pi/6, 7pi/6, 11pi/6)
// and t < 2pi + pi/6, written out piece by piece.
double integral_of_saturated_sine(double t) {
  const double a = 0.5, t1 = M_PI / 6, t2 = 5 * M_PI / 6, t3 = 7 * M_PI / 6, t4 = 11 * M_PI / 6;
  const double i1 = 1 - std::cos(t1), i2 = i1 + a * (t2 - t1), i3 = i2 + std::cos(t2) - std::cos(t3),
               i4 = i3 - a * (t4 - t3);
  if (t < t1) return 1 - std::cos(t);
  if (t < t2) return i1 + a * (t - t1);
  if (t < t3) return i2 + std::cos(t2) - std::cos(t);
  if (t < t4) return i3 - a * (t - t3);
  return i4 + std::cos(t4) - std::cos(t);
}

TEST(Saturation, CornersAreLocatedInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: saturated_sine
blocks:
  drive: {type: sine, amplitude: 1, frequency: 1/(2*pi)}
  clip:  {type: saturation, lower: -0.5, upper: 0.5}
  area:  {type: integrator, x0: 0}
wires:
  - drive.out -> clip.in
  - clip.out -> area.in
log: [clip.out, area.out]
simulation:
  t_end: 6
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {M_PI / 6, 5 * M_PI / 6, 7 * M_PI / 6, 11 * M_PI / 6}, 1e-9);
  const auto clipped = table.series("clip.out[0]"), area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(clipped[r], std::clamp(std::sin(t), -0.5, 0.5), 1e-12) << "t = " << t;
    EXPECT_NEAR(area[r], integral_of_saturated_sine(t), 1e-8) << "t = " << t;
  }
}

TEST(Saturation, BadLimitsAreClearErrors) {
  auto diagram = [](const std::string& limits) {
    return "rigflow: 1\nname: bad\nblocks:\n  u: {type: constant, value: 0}\n  s: {type: saturation, " + limits +
           "}\nwires: [u.out -> s.in]\n";
  };
  const std::string inverted = load_error(diagram("lower: 1, upper: -1"));
  EXPECT_EQ(inverted.rfind("test.yaml:5:3: error: block 's': 'lower' must not exceed 'upper'", 0), 0u) << inverted;
  const std::string lengths = load_error(diagram("lower: [0, 0], upper: [1, 1, 1]"));
  EXPECT_NE(lengths.find("'lower' has 2 elements but 'upper' has 3"), std::string::npos) << lengths;
  EXPECT_NE(load_error(diagram("lower: 0")).find("missing required parameter 'upper'"), std::string::npos);
  // A vector limit fixes the width, so a scalar input is a width mismatch.
  EXPECT_NE(load_error(diagram("lower: [0, 0], upper: 1")).find("width mismatch"), std::string::npos);
}

// CVODE can return an event with the input exactly on a limit (the zero-crossing function is
// then exactly 0 and CVODE will not report it again). The crossing's direction must decide.
TEST(Saturation, AnEventExactlyOnTheLimitEntersTheModeItsDirectionGives) {
  Saturation block(vec({-1.0}), vec({1.0}));
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({-1.0}));  // exactly on the lower limit, falling
  evaluator.fire_zero_crossing(0, -1);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], Saturation::kBelow);
  evaluator.set_input(0, vec({-1.0 - 1e-9}));
  EXPECT_EQ(evaluator.output(0)[0], -1.0);
  evaluator.set_input(0, vec({1.0}));  // exactly on the upper limit, rising
  evaluator.fire_zero_crossing(1, +1);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], Saturation::kAbove);
  evaluator.fire_zero_crossing(1, -1);  // leaving it again
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], Saturation::kLinear);
}

// The case that exposed it: the pendulum's gyro (paper 000 Fig. 4) driven past 100 deg/s, with
// outputs every millisecond. The saturated signal must never exceed the range.
TEST(Saturation, GyroOfThePendulumNeverPassesItsRange) {
  LoadOptions options;
  options.overrides["plant.initial"] = "[0.163607, 0, -0.3490658503988659, 0]";
  auto compiled = compile_file(source_path("diagrams/tlip_momentum.yaml"), options);
  SimulationSpec spec = compiled->diagram().simulation;
  spec.t_end = 0.05;  // the gyro saturates at 0.0275 s; the unlimited motor then runs away
  spec.dt_out = 0.001;
  Simulator simulator(*compiled, spec);
  ResultTable table;
  simulator.run(table);
  const double range = 100.0 * M_PI / 180.0;
  double peak_rate = 0.0;
  for (int r = 0; r < table.rows(); ++r) {
    EXPECT_LE(std::abs(table.value(r, table.column("gyro.out[0]"))), range) << "t = " << table.times()[r];
    peak_rate = std::max(peak_rate, std::abs(table.value(r, table.column("plant.x[1]"))));
  }
  EXPECT_GT(peak_rate, range);  // the plant did pass the range, so the test means something
}

}  // namespace
}  // namespace rigflow::testing
