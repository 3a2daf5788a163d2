// The expression block: values against hand-computed ones, feedthrough only from the inputs the
// formula uses, errors placed at the formula, no allocation while evaluating, and a damped
// oscillator built around it against the analytic solution.
#include "blocks/math/expression.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/blocks/allocation_counter.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Expression, EvaluatesFormulaOverInputsAndConstants) {
  Expression block({"x", "v"}, "-k*x - c*v", {{"k", 4.0}, {"c", 0.5}});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 2.0));
  evaluator.set_input(1, Eigen::VectorXd::Constant(1, -3.0));
  EXPECT_DOUBLE_EQ(evaluator.output(0)[0], -4.0 * 2.0 - 0.5 * -3.0);
  // New inputs are picked up on every evaluation (the bound scratch is refreshed).
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, -1.0));
  EXPECT_DOUBLE_EQ(evaluator.output(0)[0], 4.0 + 1.5);
}

TEST(Expression, KnowsPiAndFunctions) {
  Expression block({"a"}, "sin(a) + cos(pi) + sqrt(16) + e^0", {});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, M_PI / 2));
  EXPECT_NEAR(evaluator.output(0)[0], 1.0 - 1.0 + 4.0 + 1.0, 1e-15);
}

TEST(Expression, FeedthroughOnlyFromInputsTheFormulaUses) {
  Expression block({"x", "v", "unused"}, "3*x + v^2", {});
  ASSERT_EQ(block.inputs().size(), 3u);
  EXPECT_EQ(block.inputs()[0].name, "x");
  EXPECT_EQ(block.inputs()[1].name, "v");
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
  EXPECT_TRUE(block.has_direct_feedthrough(0, 1));
  EXPECT_FALSE(block.has_direct_feedthrough(0, 2));
}

TEST(Expression, UnusedInputDoesNotMakeAnAlgebraicLoop) {
  // out feeds its own unused input `y`: a loop of wires but not of direct feedthrough.
  const std::string yaml = R"(
rigflow: 1
name: loop
blocks:
  u: {type: constant, value: 2}
  f: {type: expression, inputs: [x, y], formula: "3*x"}
wires:
  - u.out -> f.x
  - f.out -> f.y
simulation: {t_end: 1}
)";
  ResultTable table = simulate_text(yaml);
  EXPECT_DOUBLE_EQ(table.series("f.out[0]").back(), 6.0);
  // Using y makes it a real loop, which the builder must refuse.
  std::string looped = yaml;
  looped.replace(looped.find("\"3*x\""), 5, "\"3*x + y\"");
  EXPECT_NE(load_error(looped).find("algebraic loop"), std::string::npos) << load_error(looped);
}

TEST(Expression, EvaluationDoesNotAllocate) {
  Expression block({"x", "v"}, "-k*x - c*v + sin(x)*exp(-v) + (x > 0 ? 1 : -1)", {{"k", 4.0}, {"c", 0.5}});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 0.3));
  evaluator.set_input(1, Eigen::VectorXd::Constant(1, 0.2));
  Context context = evaluator.context();
  block.calc_outputs(context);  // warm-up outside the count
  const long allocations = allocations_during([&] {
    for (int i = 0; i < 100; ++i) block.calc_outputs(context);
  });
  EXPECT_EQ(allocations, 0);
  // The counter itself works: a std::string of this size allocates.
  EXPECT_GT(allocations_during([] { std::string s(100, 'x'); }), 0);
}

TEST(Expression, UsesDiagramParametersAndSimulatesDampedOscillator) {
  // x'' = -k x - c v with x(0) = 1, v(0) = 0: underdamped, omega_d = sqrt(k - c^2/4).
  const std::string yaml = R"(
rigflow: 1
name: oscillator
parameters:
  k: 4
  c: 0.4
blocks:
  force: {type: expression, inputs: [x, v], formula: "-k*x - c*v"}
  v: {type: integrator, x0: 0}
  x: {type: integrator, x0: 1}
wires:
  - x.out -> force.x
  - v.out -> force.v
  - force.out -> v.in
  - v.out -> x.in
log: [x.out]
simulation:
  t_end: 5
  dt_out: 0.05
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)";
  ResultTable table = simulate_text(yaml);
  const auto x = table.series("x.out[0]");
  const double k = 4.0, c = 0.4, sigma = c / 2, omega = std::sqrt(k - sigma * sigma);
  ASSERT_GT(table.rows(), 90);
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const double exact = std::exp(-sigma * t) * (std::cos(omega * t) + sigma / omega * std::sin(omega * t));
    EXPECT_NEAR(x[r], exact, 1e-7) << "t = " << t;
  }
}

TEST(Expression, FormulaErrorIsPlacedAtTheFormula) {
  const std::string yaml =
      "rigflow: 1\n"
      "name: bad\n"
      "blocks:\n"
      "  u: {type: constant, value: 1}\n"
      "  f: {type: expression, inputs: [x], formula: \"2*x +\"}\n"
      "wires: [u.out -> f.x]\n";
  const std::string error = load_error(yaml);
  // Line 5; the formula's value starts at column 47.
  EXPECT_EQ(error.rfind("test.yaml:5:47: error: block 'f': ", 0), 0u) << error;
  EXPECT_NE(error.find("2*x +"), std::string::npos) << error;
}

TEST(Expression, UnknownNameSuggestsTheClosestOne) {
  const std::string yaml =
      "rigflow: 1\n"
      "name: bad\n"
      "parameters: {gain: 3}\n"
      "blocks:\n"
      "  u: {type: constant, value: 1}\n"
      "  f: {type: expression, inputs: [x], formula: \"gian*x\"}\n"
      "wires: [u.out -> f.x]\n";
  const std::string error = load_error(yaml);
  EXPECT_EQ(error.rfind("test.yaml:6:47: error:", 0), 0u) << error;
  EXPECT_NE(error.find("unknown name 'gian'"), std::string::npos) << error;
  EXPECT_NE(error.find("did you mean 'gain'"), std::string::npos) << error;
}

TEST(Expression, BadInputNamesAreErrorsAtTheInputs) {
  auto yaml = [](const std::string& inputs) {
    return "rigflow: 1\nname: bad\nparameters: {k: 1}\nblocks:\n  f: {type: expression, inputs: " + inputs +
           ", formula: \"1\"}\n";
  };
  const std::string twice = load_error(yaml("[x, x]"));
  EXPECT_EQ(twice.rfind("test.yaml:5:33: error:", 0), 0u) << twice;
  EXPECT_NE(twice.find("given twice"), std::string::npos) << twice;
  EXPECT_NE(load_error(yaml("[2x]")).find("not a valid name"), std::string::npos) << load_error(yaml("[2x]"));
  EXPECT_NE(load_error(yaml("[k]")).find("name of a diagram parameter"), std::string::npos);
  EXPECT_THROW(Expression({"x"}, "", {}), std::invalid_argument);
  EXPECT_THROW(Expression({"x"}, "x*(", {}), FormulaError);
}

TEST(Expression, BlockScalarFormulaWithNewlines) {
  Expression block({"x"}, "x*x\n+ 1\n", {});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_DOUBLE_EQ(evaluator.output(0)[0], 10.0);
}

}  // namespace
}  // namespace rigflow::testing
