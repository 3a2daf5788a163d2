// unit_delay: outputs the previous hit's input (x0 at the first), has no direct feedthrough,
// and breaks a feedback loop so a discrete counter can be built from it.
#include "blocks/discrete/unit_delay.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(UnitDelay, OutputsThePreviousInput) {
  UnitDelay block(Eigen::Vector2d(1.0, 2.0), 0.5);
  EXPECT_FALSE(block.has_direct_feedthrough(0, 0));
  EXPECT_EQ(block.sample_period(), 0.5);
  EXPECT_EQ(block.sample_offset(), 0.0);
  ASSERT_EQ(block.outputs()[0].width, 2);
  BlockEvaluator evaluator(block);
  const Eigen::Vector2d inputs[] = {{10, 20}, {11, 21}, {12, 22}};
  Eigen::Vector2d previous(1.0, 2.0);  // x0
  for (const Eigen::Vector2d& u : inputs) {
    evaluator.set_input(0, u);
    EXPECT_EQ(evaluator.output(0), Eigen::VectorXd(previous));
    evaluator.update_discrete_state();  // one hit
    previous = u;
  }
  EXPECT_EQ(evaluator.discrete_state(), Eigen::VectorXd(Eigen::Vector2d(12, 22)));
}

TEST(UnitDelay, OutputIgnoresTheCurrentInput) {
  UnitDelay block(Eigen::VectorXd::Constant(1, 3.0), 1.0);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, std::nan("")));
  EXPECT_EQ(evaluator.output(0)[0], 3.0);
}

TEST(UnitDelay, RejectsBadParameters) {
  EXPECT_THROW(UnitDelay(Eigen::VectorXd(), 0.1), std::invalid_argument);
  EXPECT_THROW(UnitDelay(Eigen::VectorXd::Zero(1), 0.0), std::invalid_argument);
  EXPECT_THROW(UnitDelay(Eigen::VectorXd::Zero(1), 0.1, 0.15), std::invalid_argument);
  const std::string error = load_error(R"(rigflow: 1
name: bad
blocks:
  u: {type: constant, value: 1}
  delay: {type: unit_delay, period: -1}
wires:
  - u.out -> delay.in
)");
  EXPECT_NE(error.find("test.yaml:5:"), std::string::npos) << error;
  EXPECT_NE(error.find("block 'delay': sample period must be positive"), std::string::npos) << error;
}

TEST(UnitDelay, CountsHitsInAFeedbackLoop) {
  // next = delay + 1 fed back through the delay: at the hit t_k = 0.03 + 0.1 k the delay shows
  // k (x0 = 0), before the first hit 0; the sum (continuous) shows delay + 1 at all times.
  ResultTable table = simulate_text(R"(rigflow: 1
name: counter
blocks:
  one: {type: constant, value: 1}
  next: {type: sum, signs: "++"}
  delay: {type: unit_delay, x0: 0, period: 0.1, offset: 0.03}
wires:
  - one.out -> next.in0
  - delay.out -> next.in1
  - next.out -> delay.in
log: [delay.out, next.out]
simulation:
  t_end: 1
  dt_out: 0.01
)");
  ASSERT_EQ(table.rows(), 101);
  const auto delay = table.series("delay.out[0]"), next = table.series("next.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    // t = 0.01 r; hits at r = 3, 13, 23, ...
    const double expected = r < 3 ? 0.0 : static_cast<double>((r - 3) / 10);
    EXPECT_EQ(delay[r], expected) << "t = " << table.times()[r];
    EXPECT_EQ(next[r], expected + 1.0) << "t = " << table.times()[r];
  }
}

}  // namespace
}  // namespace rigflow::testing
