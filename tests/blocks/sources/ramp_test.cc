// The ramp block: values before and after the start, the mode and zero crossing at the start,
// the frozen-mode output, and a simulation whose kink time and integral are analytic.
#include "blocks/sources/ramp.h"

#include <algorithm>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Ramp, ValueBeforeAndAfterTheStart) {
  Ramp block(2.0, 1.0, 3.0);
  BlockEvaluator evaluator(block);
  evaluator.set_time(0.5);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 0);
  EXPECT_EQ(evaluator.output(0)[0], 3.0);
  evaluator.set_time(1.75);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 1);
  EXPECT_EQ(evaluator.output(0)[0], 3.0 + 2.0 * 0.75);
}

TEST(Ramp, HasNoInputsSoNoFeedthrough) {
  Ramp block(1.0, 0.0, 0.0);
  EXPECT_TRUE(block.inputs().empty());
  ASSERT_EQ(block.outputs().size(), 1u);
}

TEST(Ramp, ZeroCrossingChangesSignAtTheStart) {
  Ramp block(1.0, 2.0, 0.0);
  BlockEvaluator evaluator(block);
  evaluator.set_time(2.0 - 1e-12);
  evaluator.update_modes();
  const int mode_before = evaluator.modes()[0];
  const double before = evaluator.zero_crossings()[0];
  evaluator.set_time(2.0 + 1e-12);
  evaluator.update_modes();
  EXPECT_LT(before, 0.0);
  EXPECT_GT(evaluator.zero_crossings()[0], 0.0);
  EXPECT_EQ(mode_before, 0);
  EXPECT_EQ(evaluator.modes()[0], 1);
}

TEST(Ramp, OutputFollowsTheFrozenMode) {
  Ramp block(1.0, 2.0, 5.0);
  BlockEvaluator evaluator(block);
  evaluator.set_time(0.0);
  evaluator.update_modes();
  evaluator.set_time(3.0);  // past the start, but no event yet: still the flat branch
  EXPECT_EQ(evaluator.output(0)[0], 5.0);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 6.0);
  evaluator.set_time(1.5);  // the rising branch continued backwards, as the solver may probe
  EXPECT_EQ(evaluator.output(0)[0], 4.5);
}

TEST(Ramp, KinkIsLocatedAndIntegralIsExact) {
  auto compiled = compile_text(R"(
rigflow: 1
name: ramp
blocks:
  r: {type: ramp, slope: -3, start_time: 700 ms, initial_value: 0.5}
  area: {type: integrator, x0: 0}
wires: [r.out -> area.in]
log: [r.out, area.out]
simulation:
  t_end: 2
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {0.7}, 1e-12);
  const auto r = table.series("r.out[0]"), area = table.series("area.out[0]");
  for (int row = 0; row < table.rows(); ++row) {
    const double t = table.times()[row], after = std::max(0.0, t - 0.7);
    EXPECT_NEAR(r[row], 0.5 - 3.0 * after, 1e-12) << "t = " << t;
    EXPECT_NEAR(area[row], 0.5 * t - 1.5 * after * after, 1e-9) << "t = " << t;
  }
}

TEST(Ramp, DefaultsAreAUnitSlopeFromZero) {
  ResultTable table = simulate_text(
      "rigflow: 1\nname: r\nblocks:\n  r: {type: ramp}\nlog: [r.out]\nsimulation: {t_end: 2, dt_out: 0.5}\n");
  for (int row = 0; row < table.rows(); ++row) EXPECT_NEAR(table.value(row, 0), table.times()[row], 1e-15);
}

}  // namespace
}  // namespace rigflow::testing
