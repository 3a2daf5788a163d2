// The sum block: signed sums per element, feedthrough from every input, errors.
#include "blocks/math/sum.h"

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Sum, SignedSumPerElement) {
  Sum block("+-+");
  block.resolve_widths({2, 2, 2});
  BlockEvaluator evaluator(block);
  Eigen::VectorXd a(2), b(2), c(2), expected(2);
  a << 1, 10;
  b << 4, -3;
  c << 0.5, 2;
  expected << 1 - 4 + 0.5, 10 + 3 + 2;
  evaluator.set_input(0, a);
  evaluator.set_input(1, b);
  evaluator.set_input(2, c);
  EXPECT_EQ(evaluator.output(0), expected);
}

TEST(Sum, SingleMinusNegates) {
  Sum block("-");
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_EQ(evaluator.output(0)[0], -3.0);
}

TEST(Sum, HasDirectFeedthroughFromEveryInput) {
  Sum block("+-");
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
  EXPECT_TRUE(block.has_direct_feedthrough(0, 1));
}

TEST(Sum, BadSignsAndWidthsAreErrors) {
  EXPECT_THROW(Sum(""), std::invalid_argument);
  EXPECT_THROW(Sum("+*"), std::invalid_argument);
  Sum block("++");
  EXPECT_THROW(block.resolve_widths({2, 3}), std::invalid_argument);
  const std::string error = load_error(R"(
rigflow: 1
name: bad
blocks:
  a: {type: constant, value: [1, 2]}
  b: {type: constant, value: 1}
  s: {type: sum}
wires: [a.out -> s.in0, b.out -> s.in1]
)");
  // At the wire whose width differs from in0's (line 8, column 25: b.out), naming both wires.
  EXPECT_NE(error.find("the wires: b.out (width 1) -> s.in1, a.out (width 2) -> s.in0"), std::string::npos) << error;
  EXPECT_EQ(error.rfind("test.yaml:8:25: error: block 's': inputs of a sum must have one width", 0), 0u) << error;
}

TEST(Sum, FeedbackLoopThroughSumIsAnAlgebraicLoop) {
  const std::string error = load_error(R"(
rigflow: 1
name: loop
blocks:
  u: {type: constant, value: 1}
  s: {type: sum, signs: "+-"}
wires: [u.out -> s.in0, s.out -> s.in1]
)");
  EXPECT_NE(error.find("algebraic loop"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigflow::testing
