// The sign block: values per element, the frozen side, crossing functions that are never exactly
// zero, and a simulation of sign(sin t) whose jump times and integral are the analytic ones.
#include "blocks/math/sign.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Sign, GivesMinusOneZeroOrOne) {
  Sign block;
  block.resolve_widths({4});
  ASSERT_EQ(block.num_modes(), 4);
  ASSERT_EQ(block.num_zero_crossings(), 4);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({-2.0, 0.0, 3.5, -1e-300}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0), vec({-1.0, 0.0, 1.0, -1.0}));
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
}

TEST(Sign, OutputFollowsTheFrozenSide) {
  Sign block;
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.5}));
  evaluator.update_modes();
  evaluator.set_input(0, vec({-0.25}));
  EXPECT_EQ(evaluator.output(0)[0], 1.0);  // until the event
  EXPECT_LT(evaluator.zero_crossings()[0], 0.0);  // the function has changed sign
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], -1.0);
}

TEST(Sign, CrossingFunctionIsNeverExactlyZero) {
  Sign block;
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.0}));
  evaluator.update_modes();  // on zero
  EXPECT_EQ(evaluator.output(0)[0], 0.0);
  EXPECT_EQ(evaluator.zero_crossings()[0], -1.0);
  evaluator.set_input(0, vec({1e-12}));
  EXPECT_EQ(evaluator.zero_crossings()[0], 1.0);  // leaving zero either way is a change of sign
  evaluator.set_input(0, vec({-1e-12}));
  EXPECT_EQ(evaluator.zero_crossings()[0], 1.0);
  evaluator.set_input(0, vec({2.0}));
  evaluator.update_modes();  // positive side: an exact zero still counts as positive
  evaluator.set_input(0, vec({0.0}));
  EXPECT_EQ(evaluator.zero_crossings()[0], 1.0);
}

// The integral of sign(sin s) over [0, t], t < 3 pi.
double integral_of_sign_of_sine(double t) {
  if (t < M_PI) return t;
  if (t < 2 * M_PI) return 2 * M_PI - t;
  return t - 2 * M_PI;
}

TEST(Sign, JumpsAreLocatedInASimulation) {
  // sin t starts exactly at 0: the output is 0 there and +1 as soon as the input leaves 0.
  auto compiled = compile_text(R"(
rigflow: 1
name: sign_sine
blocks:
  drive: {type: sine, frequency: 1/(2*pi)}
  s:     {type: sign}
  area:  {type: integrator, x0: 0}
wires:
  - drive.out -> s.in
  - s.out -> area.in
log: [s.out, area.out]
simulation:
  t_end: 7
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {0.0, M_PI, 2 * M_PI}, 1e-9);
  const auto area = table.series("area.out[0]"), s = table.series("s.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(area[r], integral_of_sign_of_sine(t), 1e-8) << "t = " << t;
    if (r > 0) {
      EXPECT_EQ(s[r], std::sin(t) > 0 ? 1.0 : -1.0) << "t = " << t;
    }
  }
}

}  // namespace
}  // namespace rigflow::testing
