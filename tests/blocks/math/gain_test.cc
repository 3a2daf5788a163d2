// The gain block: scalar gains of inherited width, matrix gains, feedthrough, width errors.
#include "blocks/math/gain.h"

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Gain, ScalarGainTakesTheInputWidth) {
  Gain block(Eigen::MatrixXd::Constant(1, 1, -2.5));
  EXPECT_EQ(block.inputs()[0].width, kInheritedWidth);
  block.resolve_widths({3});
  EXPECT_EQ(block.outputs()[0].width, 3);
  BlockEvaluator evaluator(block);
  Eigen::VectorXd in(3), expected(3);
  in << 1, -2, 0.5;
  expected << -2.5, 5, -1.25;
  evaluator.set_input(0, in);
  EXPECT_EQ(evaluator.output(0), expected);
}

TEST(Gain, MatrixGainMultiplies) {
  Eigen::MatrixXd k(2, 3);
  k << 1, 2, 3, -1, 0, 4;
  Gain block(k);
  EXPECT_EQ(block.inputs()[0].width, 3);
  EXPECT_EQ(block.outputs()[0].width, 2);
  BlockEvaluator evaluator(block);
  Eigen::VectorXd in(3), expected(2);
  in << 1, 1, 2;
  expected << 1 + 2 + 6, -1 + 0 + 8;  // worked by hand
  evaluator.set_input(0, in);
  EXPECT_EQ(evaluator.output(0), expected);
}

TEST(Gain, HasDirectFeedthrough) {
  EXPECT_TRUE(Gain(Eigen::MatrixXd::Constant(1, 1, 2.0)).has_direct_feedthrough(0, 0));
  EXPECT_TRUE(Gain(Eigen::MatrixXd::Identity(2, 2)).has_direct_feedthrough(0, 0));
}

TEST(Gain, MatrixFromYamlAndWidthMismatch) {
  const std::string good = R"(
rigflow: 1
name: g
blocks:
  v: {type: constant, value: [1, 2]}
  g: {type: gain, k: [[0, 1], [2, 0], [1, 1]]}
wires: [v.out -> g.in]
log: [g.out]
simulation: {t_end: 1}
)";
  ResultTable table = simulate_text(good);
  EXPECT_EQ(table.series("g.out[0]").back(), 2.0);
  EXPECT_EQ(table.series("g.out[1]").back(), 2.0);
  EXPECT_EQ(table.series("g.out[2]").back(), 3.0);
  std::string bad = good;
  bad.replace(bad.find("[1, 2]"), 6, "[1, 2, 3]");
  const std::string error = load_error(bad);
  EXPECT_NE(error.find("width mismatch: v.out has width 3 but g.in has width 2"), std::string::npos) << error;
  EXPECT_THROW(Gain(Eigen::MatrixXd(0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
