// The dead_zone block: values per element, modes and zero crossings that switch exactly at the
// band edges, the frozen-mode output, and a simulation whose edge times and integral are compared
// with the analytic ones.
#include "blocks/math/dead_zone.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(DeadZone, RemovesTheBand) {
  DeadZone block(vec({-0.5}), vec({1.0}));
  block.resolve_widths({4});
  ASSERT_EQ(block.num_modes(), 4);
  ASSERT_EQ(block.num_zero_crossings(), 8);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({-2.0, -0.25, 0.75, 3.0}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0), vec({-1.5, 0.0, 0.0, 2.0}));
  EXPECT_EQ(evaluator.modes()[0], DeadZone::kBelow);
  EXPECT_EQ(evaluator.modes()[1], DeadZone::kDead);
  EXPECT_EQ(evaluator.modes()[3], DeadZone::kAbove);
}

TEST(DeadZone, VectorBandEdgesSetTheWidth) {
  DeadZone block(vec({-1.0, 0.0}), vec({1.0, 0.0}));
  ASSERT_TRUE(block.widths_resolved());
  EXPECT_EQ(block.inputs()[0].width, 2);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.5, -0.25}));
  evaluator.update_modes();
  // A zero-width band passes the input through.
  EXPECT_EQ(evaluator.output(0), vec({0.0, -0.25}));
}

TEST(DeadZone, HasDirectFeedthrough) {
  DeadZone block(vec({-1.0}), vec({1.0}));
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
}

TEST(DeadZone, ZeroCrossingsChangeSignWhereTheModeChanges) {
  DeadZone block(vec({-1.0}), vec({2.0}));
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  const double tiny = 1e-9;
  struct Case {
    double input;
    int mode;
  };
  Eigen::VectorXd previous;
  int previous_mode = -1;
  for (const Case& c : {Case{-1.0 - tiny, DeadZone::kBelow}, Case{-1.0 + tiny, DeadZone::kDead},
                        Case{2.0 - tiny, DeadZone::kDead}, Case{2.0 + tiny, DeadZone::kAbove}}) {
    evaluator.set_input(0, vec({c.input}));
    evaluator.update_modes();
    EXPECT_EQ(evaluator.modes()[0], c.mode) << "in = " << c.input;
    const Eigen::VectorXd z = evaluator.zero_crossings();
    if (previous.size()) {
      // A zero crossing changes sign exactly when the mode does.
      const bool sign_changed = (z[0] > 0) != (previous[0] > 0) || (z[1] > 0) != (previous[1] > 0);
      EXPECT_EQ(sign_changed, c.mode != previous_mode) << "in = " << c.input;
    }
    previous = z;
    previous_mode = c.mode;
  }
}

TEST(DeadZone, OutputFollowsTheFrozenMode) {
  DeadZone block(vec({-1.0}), vec({1.0}));
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.0}));
  evaluator.update_modes();
  evaluator.set_input(0, vec({1.5}));
  EXPECT_EQ(evaluator.output(0)[0], 0.0);  // still in the dead mode until the event
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 0.5);
  evaluator.set_input(0, vec({0.5}));
  EXPECT_EQ(evaluator.output(0)[0], -0.5);  // the above branch, continued smoothly
}

TEST(DeadZone, PlusSaturationIsTheIdentity) {
  // dead_zone(x) + saturation(x) = x for the same band: an independent check of both.
  const std::string yaml = R"(
rigflow: 1
name: identity
blocks:
  drive: {type: sine, amplitude: 2, frequency: 0.3}
  dead:  {type: dead_zone, start: -0.5, end: 1.25}
  clip:  {type: saturation, lower: -0.5, upper: 1.25}
  total: {type: sum, signs: "++"}
wires:
  - drive.out -> dead.in
  - drive.out -> clip.in
  - dead.out -> total.in0
  - clip.out -> total.in1
log: [drive.out, total.out]
simulation: {t_end: 5, dt_out: 0.01}
)";
  ResultTable table = simulate_text(yaml);
  const auto drive = table.series("drive.out[0]"), total = table.series("total.out[0]");
  for (int r = 0; r < table.rows(); ++r) EXPECT_NEAR(total[r], drive[r], 1e-14) << "t = " << table.times()[r];
}

// Integral of the dead zone [-1/2, 1/2] applied to sin s over [0, t], t < 2pi + pi/6.
double integral_of_dead_zone_sine(double t) {
  const double a = 0.5, t1 = M_PI / 6, t2 = 5 * M_PI / 6, t3 = 7 * M_PI / 6, t4 = 11 * M_PI / 6;
  const double i2 = std::cos(t1) - std::cos(t2) - a * (t2 - t1);
  const double i4 = i2 + std::cos(t3) - std::cos(t4) + a * (t4 - t3);
  if (t < t1) return 0.0;
  if (t < t2) return std::cos(t1) - std::cos(t) - a * (t - t1);
  if (t < t3) return i2;
  if (t < t4) return i2 + std::cos(t3) - std::cos(t) + a * (t - t3);
  return i4;
}

TEST(DeadZone, BandEdgesAreLocatedInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: dead_sine
blocks:
  drive: {type: sine, frequency: 1/(2*pi)}
  dead:  {type: dead_zone, start: -0.5, end: 0.5}
  area:  {type: integrator, x0: 0}
wires:
  - drive.out -> dead.in
  - dead.out -> area.in
log: [area.out]
simulation:
  t_end: 6
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {M_PI / 6, 5 * M_PI / 6, 7 * M_PI / 6, 11 * M_PI / 6}, 1e-9);
  const auto area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r)
    EXPECT_NEAR(area[r], integral_of_dead_zone_sine(table.times()[r]), 1e-8) << "t = " << table.times()[r];
}

TEST(DeadZone, InvertedBandIsAnError) {
  const std::string error = load_error(
      "rigflow: 1\nname: bad\nblocks:\n  d: {type: dead_zone, start: 1, end: 0}\n");
  EXPECT_EQ(error.rfind("test.yaml:4:3: error: block 'd': 'start' must not exceed 'end'", 0), 0u) << error;
  EXPECT_THROW(DeadZone(vec({0.0, 0.0}), vec({1.0, 1.0, 1.0})), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
