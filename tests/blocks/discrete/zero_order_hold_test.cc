// zero_order_hold: copies its input at a hit, inherits its width, feeds through, and in a
// simulation holds the sample of a ramp from one hit t_k = offset + k*period to the next.
#include "blocks/discrete/zero_order_hold.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(ZeroOrderHold, CopiesItsInputAtAHitAndInheritsTheWidth) {
  ZeroOrderHold block(0.1, 0.05);
  EXPECT_EQ(block.sample_period(), 0.1);
  EXPECT_EQ(block.sample_offset(), 0.05);
  EXPECT_EQ(block.inputs()[0].width, kInheritedWidth);
  block.resolve_widths({3});
  ASSERT_EQ(block.outputs()[0].width, 3);
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::Vector3d(1.5, -2.0, 7.0));
  EXPECT_EQ(evaluator.output(0), Eigen::VectorXd(Eigen::Vector3d(1.5, -2.0, 7.0)));
  EXPECT_EQ(block.num_discrete_states(), 0);
}

TEST(ZeroOrderHold, RejectsBadSampleTimes) {
  EXPECT_THROW(ZeroOrderHold(0.0), std::invalid_argument);
  EXPECT_THROW(ZeroOrderHold(-1.0), std::invalid_argument);
  EXPECT_THROW(ZeroOrderHold(0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(ZeroOrderHold(0.1, -0.01), std::invalid_argument);
  const std::string error = load_error(R"(rigflow: 1
name: bad
blocks:
  u: {type: constant, value: 1}
  hold: {type: zero_order_hold, period: 0.1, offset: 0.2}
wires:
  - u.out -> hold.in
)");
  EXPECT_NE(error.find("test.yaml:5:"), std::string::npos) << error;
  EXPECT_NE(error.find("block 'hold': sample offset must lie in [0, period)"), std::string::npos) << error;
}

TEST(ZeroOrderHold, HoldsTheSampleOfARampBetweenHits) {
  // ramp(t) = t (an integrator of 1). The hold samples it at t_k = 0.1 + 0.25 k, so for
  // t >= 0.1 it shows t_k with k = floor((t - 0.1)/0.25), and 0 before the first hit.
  ResultTable table = simulate_text(R"(rigflow: 1
name: hold_ramp
blocks:
  one: {type: constant, value: 1}
  ramp: {type: integrator, x0: 0}
  hold: {type: zero_order_hold, period: 0.25, offset: 0.1}
wires:
  - one.out -> ramp.in
  - ramp.out -> hold.in
log: [ramp.out, hold.out]
simulation:
  t_end: 2
  dt_out: 0.05
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  ASSERT_EQ(table.rows(), 41);
  const auto ramp = table.series("ramp.out[0]"), hold = table.series("hold.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const int step = r;  // t = 0.05 * step; hits are at steps 2, 7, 12, ... (t = 0.1 + 0.25 k)
    const double t = table.times()[r];
    EXPECT_NEAR(ramp[r], t, 1e-9);
    const double expected = step < 2 ? 0.0 : 0.05 * (2 + 5 * ((step - 2) / 5));
    EXPECT_NEAR(hold[r], expected, 1e-9) << "t = " << t;
  }
}

}  // namespace
}  // namespace rigflow::testing
