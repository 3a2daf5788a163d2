// relational: each operator on pairs below, at and above, a threshold instead of a second input,
// a simulation of sin t > 1/2 whose flips and time spent true are the analytic ones, and a step
// that lands exactly on the threshold.
#include "blocks/logic/relational.h"

#include <algorithm>
#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

Eigen::VectorXd compare(const std::string& op_text, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Relational::Operator op;
  EXPECT_TRUE(Relational::parse_operator(op_text, op)) << op_text;
  Relational block(op, Eigen::VectorXd());
  block.resolve_widths({static_cast<int>(a.size()), static_cast<int>(b.size())});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, a);
  evaluator.set_input(1, b);
  evaluator.update_modes();
  return evaluator.output(0);
}

TEST(Relational, EachOperatorBelowAtAndAbove) {
  const Eigen::VectorXd a = vec({1.0, 2.0, 3.0}), b = vec({2.0, 2.0, 2.0});
  EXPECT_EQ(compare("<", a, b), vec({1, 0, 0}));
  EXPECT_EQ(compare("<=", a, b), vec({1, 1, 0}));
  EXPECT_EQ(compare(">", a, b), vec({0, 0, 1}));
  EXPECT_EQ(compare(">=", a, b), vec({0, 1, 1}));
  EXPECT_EQ(compare("==", a, b), vec({0, 1, 0}));
  EXPECT_EQ(compare("!=", a, b), vec({1, 0, 1}));
  Relational::Operator op;
  EXPECT_FALSE(Relational::parse_operator("=>", op));
}

TEST(Relational, AgainstAThreshold) {
  Relational scalar(Relational::Operator::kGreater, vec({1.0}));
  ASSERT_EQ(scalar.inputs().size(), 1u);
  scalar.resolve_widths({2});
  BlockEvaluator evaluator(scalar);
  evaluator.set_input(0, vec({0.5, 1.5}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0), vec({0, 1}));
  Relational vector(Relational::Operator::kLessEqual, vec({0.0, 1.0, 2.0}));
  ASSERT_TRUE(vector.widths_resolved());
  BlockEvaluator per_element(vector);
  per_element.set_input(0, vec({1.0, 1.0, 1.0}));
  per_element.update_modes();
  EXPECT_EQ(per_element.output(0), vec({0, 1, 1}));
}

TEST(Relational, OutputIsFrozenUntilTheEvent) {
  Relational block(Relational::Operator::kGreaterEqual, vec({0.0}));
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({-1.0}));
  evaluator.update_modes();
  evaluator.set_input(0, vec({0.5}));
  EXPECT_EQ(evaluator.output(0)[0], 0.0);
  EXPECT_GT(evaluator.zero_crossings()[0], 0.0);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 1.0);
}

TEST(Relational, FlipsAreLocatedInASimulation) {
  // sin t > 1/2 on (pi/6, 5pi/6): the integral of the output is the time spent there.
  auto compiled = compile_text(R"(
rigflow: 1
name: above_half
blocks:
  drive: {type: sine, frequency: 1/(2*pi)}
  above: {type: relational, operator: ">", threshold: 0.5}
  time:  {type: integrator, x0: 0}
wires:
  - drive.out -> above.in
  - above.out -> time.in
log: [time.out]
simulation:
  t_end: 6
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  const double t1 = M_PI / 6, t2 = 5 * M_PI / 6;
  expect_events_near(events, {t1, t2}, 1e-9);
  const auto time = table.series("time.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(time[r], std::clamp(t, t1, t2) - t1, 1e-8) << "t = " << t;
  }
}

TEST(Relational, AStepExactlyOntoTheThresholdCountsAsEqual) {
  ResultTable table = simulate_text(R"(
rigflow: 1
name: onto_threshold
blocks:
  u:    {type: step, time: 1, before: 0, after: 2}
  ge:   {type: relational, operator: ">=", threshold: 2}
  gt:   {type: relational, operator: ">", threshold: 2}
  eq:   {type: relational, operator: "==", threshold: 2}
wires:
  - u.out -> ge.in
  - u.out -> gt.in
  - u.out -> eq.in
log: [ge.out, gt.out, eq.out]
simulation: {t_end: 2, dt_out: 0.5}
)");
  const auto ge = table.series("ge.out[0]"), gt = table.series("gt.out[0]"), eq = table.series("eq.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const bool after = table.times()[r] >= 1.0;
    EXPECT_EQ(ge[r], after ? 1.0 : 0.0) << "t = " << table.times()[r];
    EXPECT_EQ(gt[r], 0.0) << "t = " << table.times()[r];
    EXPECT_EQ(eq[r], after ? 1.0 : 0.0) << "t = " << table.times()[r];
  }
}

TEST(Relational, UnknownOperatorIsAnError) {
  const std::string error =
      load_error("rigflow: 1\nname: bad\nblocks:\n  r: {type: relational, operator: \"=>\", threshold: 1}\n");
  EXPECT_NE(error.find("'operator' must be one of <, <=, >, >=, ==, !=, got '=>'"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigflow::testing
