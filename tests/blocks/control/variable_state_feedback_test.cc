// The variable_state_feedback block: u = u0 - K (x - x0) with K an input, row-major, against the
// product worked out by hand; its widths from the inputs; a loop whose gain comes from a
// lookup_table against the closed form; placed errors.
#include "blocks/control/variable_state_feedback.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(VariableStateFeedback, IsTheOperatingPointMinusGainTimesDeviation) {
  VariableStateFeedback block(vec({1, -1, 0.5}), vec({10, 20}));
  block.resolve_widths({6, 3});
  ASSERT_EQ(block.outputs()[0].width, 2);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({1, 2, 3, -4, 5, -6}));  // K = [[1, 2, 3], [-4, 5, -6]]
  evaluator.set_input(1, vec({2, 1, 0.5}));           // x - x0 = [1, 2, 0]
  EXPECT_DOUBLE_EQ(evaluator.output(0)[0], 10 - (1 + 4));
  EXPECT_DOUBLE_EQ(evaluator.output(0)[1], 20 - (-4 + 10));
}

TEST(VariableStateFeedback, TakesItsWidthsFromTheSignals) {
  VariableStateFeedback block{Eigen::VectorXd(), Eigen::VectorXd()};
  block.resolve_widths({8, 4});
  EXPECT_EQ(block.outputs()[0].width, 2);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({1, 0, 0, 0, 0, 0, 0, 2}));
  evaluator.set_input(1, vec({3, 5, 7, 11}));
  EXPECT_DOUBLE_EQ(evaluator.output(0)[0], -3);
  EXPECT_DOUBLE_EQ(evaluator.output(0)[1], -22);
}

// x' = u = -k(t) x with the gain k(t) = 1 + t read from a table on the clock: x = exp(-(t + t^2/2)).
TEST(VariableStateFeedback, ClosesALoopWithAScheduledGain) {
  const ResultTable table = simulate_text(R"(
rigflow: 1
name: scheduled_loop
blocks:
  t: {type: clock}
  gain: {type: lookup_table, breakpoints: [0, 10], table: [[1], [11]]}
  feedback: {type: variable_state_feedback}
  x: {type: integrator, x0: [1]}
wires: [t.out -> gain.in, gain.out -> feedback.K, x.out -> feedback.x, feedback.u -> x.in]
log: [x.out]
simulation: {t_end: 2, dt_out: 0.1, solver: {method: bdf, rtol: 1e-10, atol: 1e-12}}
)");
  const auto x = table.series("x.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(x[r], std::exp(-(t + t * t / 2)), 1e-8) << "t = " << t;
  }
}

TEST(VariableStateFeedback, ReportsWidthsThatDoNotMakeAGain) {
  const std::string head = "rigflow: 1\nname: v\nblocks:\n  k: {type: constant, value: [1, 2, 3]}\n"
                           "  x: {type: constant, value: [1, 2]}\n  f: {type: variable_state_feedback";
  const std::string tail = "}\nwires: [k.out -> f.K, x.out -> f.x]\n";
  std::string error = load_error(head + tail);
  EXPECT_NE(error.find("input 'K' has width 3, not a multiple of the width of 'x' (2)"), std::string::npos) << error;
  EXPECT_NE(error.find("test.yaml:6:"), std::string::npos) << error;
  error = load_error(head + ", x0: [1, 2, 3]" + tail);
  EXPECT_NE(error.find("width"), std::string::npos) << error;
  error = load_error(head + ", x0: [.nan]" + tail);
  EXPECT_NE(error.find("test.yaml:6:"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigflow::testing
