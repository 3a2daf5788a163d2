// The abs block: values, the mode and zero crossing at zero, the frozen-mode output, and the
// integral of |sin t| through the kink at pi compared with the analytic one.
#include "blocks/math/abs.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Abs, AbsoluteValuePerElement) {
  Abs block;
  block.resolve_widths({3});
  ASSERT_EQ(block.outputs()[0].width, 3);
  ASSERT_EQ(block.num_modes(), 3);
  ASSERT_EQ(block.num_zero_crossings(), 3);
  BlockEvaluator evaluator(block);
  Eigen::VectorXd in(3);
  in << -2.5, 0.0, 4.0;
  evaluator.set_input(0, in);
  evaluator.update_modes();
  const Eigen::VectorXd out = evaluator.output(0);
  EXPECT_EQ(out[0], 2.5);
  EXPECT_EQ(out[1], 0.0);
  EXPECT_EQ(out[2], 4.0);
}

TEST(Abs, HasDirectFeedthrough) {
  Abs block;
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
}

TEST(Abs, ZeroCrossingChangesSignWhereTheModeChanges) {
  Abs block;
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, -1e-12));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], Abs::kNegative);
  const double before = evaluator.zero_crossings()[0];
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 1e-12));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], Abs::kNonNegative);
  const double after = evaluator.zero_crossings()[0];
  EXPECT_LT(before, 0.0);
  EXPECT_GT(after, 0.0);
}

TEST(Abs, OutputFollowsTheFrozenMode) {
  Abs block;
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 1.0));
  evaluator.update_modes();
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, -0.5));
  EXPECT_EQ(evaluator.output(0)[0], -0.5);  // the non-negative branch, until the event
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 0.5);
}

TEST(Abs, KinkIsLocatedInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: rectified
blocks:
  drive: {type: sine, frequency: 1/(2*pi)}
  magnitude: {type: abs}
  area: {type: integrator, x0: 0}
wires:
  - drive.out -> magnitude.in
  - magnitude.out -> area.in
log: [magnitude.out, area.out]
simulation:
  t_end: 5
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {M_PI}, 1e-9);
  const auto magnitude = table.series("magnitude.out[0]"), area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    // integral of |sin| from 0: 1 - cos t up to pi, then 3 + cos t
    const double exact = t < M_PI ? 1.0 - std::cos(t) : 3.0 + std::cos(t);
    EXPECT_NEAR(magnitude[r], std::abs(std::sin(t)), 1e-12) << "t = " << t;
    EXPECT_NEAR(area[r], exact, 1e-8) << "t = " << t;
  }
}

}  // namespace
}  // namespace rigflow::testing
