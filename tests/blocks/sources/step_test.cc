// The step block: values on both sides, the mode and zero crossing at the step time, the
// frozen-mode output, and the step located exactly in a simulation.
#include "blocks/sources/step.h"

#include <algorithm>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Step, ValuesBeforeAndAfter) {
  Step block(0.5, -1.0, 4.0);
  BlockEvaluator evaluator(block);
  evaluator.set_time(0.25);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], -1.0);
  evaluator.set_time(0.5);  // the step value holds from the step time on
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 4.0);
}

TEST(Step, HasNoInputsSoNoFeedthrough) {
  Step block(1.0, 0.0, 1.0);
  EXPECT_TRUE(block.inputs().empty());
}

TEST(Step, ZeroCrossingChangesSignWhereTheModeChanges) {
  Step block(2.0, 0.0, 1.0);
  BlockEvaluator evaluator(block);
  evaluator.set_time(2.0 - 1e-12);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 0);
  EXPECT_LT(evaluator.zero_crossings()[0], 0.0);
  evaluator.set_time(2.0 + 1e-12);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 1);
  EXPECT_GT(evaluator.zero_crossings()[0], 0.0);
}

TEST(Step, OutputFollowsTheFrozenMode) {
  Step block(2.0, 0.0, 1.0);
  BlockEvaluator evaluator(block);
  evaluator.update_modes();
  evaluator.set_time(3.0);
  EXPECT_EQ(evaluator.output(0)[0], 0.0);  // no event yet
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 1.0);
}

TEST(Step, IsLocatedExactlyInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: step
blocks:
  u: {type: step, time: 0.337, before: 2, after: -1}
  area: {type: integrator, x0: 0}
wires: [u.out -> area.in]
log: [u.out, area.out]
simulation:
  t_end: 1
  dt_out: 0.1
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {0.337}, 1e-12);
  // The integral's kink sits exactly at the step: checked at output times on both sides.
  const auto area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(area[r], 2.0 * std::min(t, 0.337) - std::max(0.0, t - 0.337), 1e-10) << "t = " << t;
  }
}

}  // namespace
}  // namespace rigflow::testing
