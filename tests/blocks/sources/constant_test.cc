// The constant block: scalar and vector values, parameter expressions, no inputs, errors.
#include "blocks/sources/constant.h"

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Constant, OutputsItsValueAtAnyTime) {
  Eigen::VectorXd value(3);
  value << 1.5, -2.0, 0.0;
  Constant block(value);
  EXPECT_EQ(block.outputs()[0].width, 3);
  BlockEvaluator evaluator(block);
  for (double t : {0.0, 7.0}) {
    evaluator.set_time(t);
    EXPECT_EQ(evaluator.output(0), value);
  }
}

TEST(Constant, HasNoInputsSoNoFeedthrough) {
  Constant block(Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_TRUE(block.inputs().empty());
}

TEST(Constant, ValuesWithExpressionsAndUnits) {
  ResultTable table = simulate_text(R"(
rigflow: 1
name: c
parameters: {a: 3}
blocks:
  c: {type: constant, value: [2*a, 90 deg, -1e-3]}
log: [c.out]
simulation: {t_end: 1}
)");
  EXPECT_EQ(table.series("c.out[0]").back(), 6.0);
  EXPECT_DOUBLE_EQ(table.series("c.out[1]").back(), M_PI / 2);
  EXPECT_EQ(table.series("c.out[2]").back(), -1e-3);
}

TEST(Constant, EmptyOrMissingValueIsAnError) {
  EXPECT_THROW(Constant(Eigen::VectorXd(0)), std::invalid_argument);
  const std::string empty = load_error("rigflow: 1\nname: bad\nblocks:\n  c: {type: constant, value: []}\n");
  EXPECT_EQ(empty.rfind("test.yaml:4:3: error: block 'c': 'value' must have at least one element", 0), 0u) << empty;
  const std::string missing = load_error("rigflow: 1\nname: bad\nblocks:\n  c: {type: constant}\n");
  EXPECT_NE(missing.find("missing required parameter 'value'"), std::string::npos) << missing;
}

}  // namespace
}  // namespace rigflow::testing
