// logic: the truth table of each operator, nonzero as true, parity for xor of three, placed
// errors for the wrong number of inputs, and (sin t > 0) and (cos t > 0) in a simulation.
#include "blocks/logic/logic.h"

#include <algorithm>
#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

Eigen::VectorXd apply(const std::string& op_text, const std::vector<Eigen::VectorXd>& inputs) {
  Logic::Operator op;
  EXPECT_TRUE(Logic::parse_operator(op_text, op)) << op_text;
  Logic block(op, static_cast<int>(inputs.size()));
  block.resolve_widths(std::vector<int>(inputs.size(), static_cast<int>(inputs[0].size())));
  BlockEvaluator evaluator(block);
  for (size_t i = 0; i < inputs.size(); ++i) evaluator.set_input(static_cast<int>(i), inputs[i]);
  return evaluator.output(0);
}

TEST(Logic, TruthTables) {
  // The four rows of two operands, written with values other than 1 for true.
  const Eigen::VectorXd a = vec({0, 0, -2, 0.5}), b = vec({0, 3, 0, 1e-300});
  EXPECT_EQ(apply("and", {a, b}), vec({0, 0, 0, 1}));
  EXPECT_EQ(apply("or", {a, b}), vec({0, 1, 1, 1}));
  EXPECT_EQ(apply("xor", {a, b}), vec({0, 1, 1, 0}));
  EXPECT_EQ(apply("nand", {a, b}), vec({1, 1, 1, 0}));
  EXPECT_EQ(apply("nor", {a, b}), vec({1, 0, 0, 0}));
  EXPECT_EQ(apply("not", {vec({0, 2.5, -1})}), vec({1, 0, 0}));
  // Three operands: xor is odd parity.
  EXPECT_EQ(apply("xor", {vec({1, 1, 1, 0}), vec({1, 1, 0, 0}), vec({1, 0, 0, 0})}), vec({1, 0, 1, 0}));
  EXPECT_EQ(apply("and", {vec({1, 1}), vec({1, 1}), vec({1, 0})}), vec({1, 0}));
  Logic::Operator op;
  EXPECT_FALSE(Logic::parse_operator("AND", op));
}

TEST(Logic, WrongNumberOfInputsIsAnError) {
  const std::string not_two =
      load_error("rigflow: 1\nname: bad\nblocks:\n  l: {type: logic, operator: not, inputs: 2}\n");
  EXPECT_EQ(not_two.rfind("test.yaml:4:43: error: block 'l': 'not' takes one input", 0), 0u) << not_two;
  const std::string and_one =
      load_error("rigflow: 1\nname: bad\nblocks:\n  l: {type: logic, operator: and, inputs: 1}\n");
  EXPECT_NE(and_one.find("'inputs' must be between 2 and 1000 for 'and'"), std::string::npos) << and_one;
  const std::string unknown = load_error("rigflow: 1\nname: bad\nblocks:\n  l: {type: logic, operator: implies}\n");
  EXPECT_NE(unknown.find("'operator' must be one of and, or, not, xor, nand, nor, got 'implies'"), std::string::npos)
      << unknown;
}

TEST(Logic, AndOfTwoComparisonsInASimulation) {
  // sin t > 0 and cos t > 0 on (0, pi/2) only, up to t = 6: the time spent true is min(t, pi/2).
  auto compiled = compile_text(R"(
rigflow: 1
name: first_quadrant
blocks:
  s:     {type: sine, frequency: 1/(2*pi)}
  c:     {type: sine, frequency: 1/(2*pi), phase: pi/2}
  sp:    {type: relational, operator: ">", threshold: 0}
  cp:    {type: relational, operator: ">", threshold: 0}
  both:  {type: logic, operator: and}
  time:  {type: integrator, x0: 0}
wires:
  - s.out -> sp.in
  - c.out -> cp.in
  - sp.out -> both.in0
  - cp.out -> both.in1
  - both.out -> time.in
log: [time.out]
simulation:
  t_end: 6
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  // sin t leaves 0 at once (the start), then the crossings at pi/2 (cos), pi (sin), 3pi/2 (cos).
  expect_events_near(events, {0.0, M_PI / 2, M_PI, 3 * M_PI / 2}, 1e-9);
  const auto time = table.series("time.out[0]");
  for (int r = 0; r < table.rows(); ++r)
    EXPECT_NEAR(time[r], std::min(table.times()[r], M_PI / 2), 1e-8) << "t = " << table.times()[r];
}

}  // namespace
}  // namespace rigflow::testing
