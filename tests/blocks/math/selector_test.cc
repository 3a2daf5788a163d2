// The selector block: picks, reorders and repeats elements; feedthrough; range checks placed at
// the block.
#include "blocks/math/selector.h"

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Selector, PicksElementsByIndex) {
  Selector block({3, 0, 3});
  EXPECT_EQ(block.outputs()[0].width, 3);
  block.resolve_widths({4});
  EXPECT_EQ(block.inputs()[0].width, 4);
  EXPECT_EQ(block.outputs()[0].width, 3);  // not the input's width
  BlockEvaluator evaluator(block);
  Eigen::VectorXd in(4), expected(3);
  in << 10, 11, 12, 13;
  expected << 13, 10, 13;
  evaluator.set_input(0, in);
  EXPECT_EQ(evaluator.output(0), expected);
}

TEST(Selector, HasDirectFeedthrough) {
  Selector block({0});
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
}

TEST(Selector, IndexOutOfRangeIsAnErrorAtTheBlock) {
  Selector block({0, 2});
  EXPECT_THROW(block.resolve_widths({2}), std::invalid_argument);
  const std::string error = load_error(R"(
rigflow: 1
name: bad
blocks:
  v: {type: constant, value: [1, 2]}
  s: {type: selector, indices: [1, 2]}
wires: [v.out -> s.in]
)");
  EXPECT_EQ(error.rfind("test.yaml:6:3: error: block 's': index 2 (entry 1 of 'indices') is out of range", 0), 0u)
      << error;
}

TEST(Selector, BadIndicesAreErrorsAtTheIndices) {
  auto error = [](const std::string& indices) {
    return load_error("rigflow: 1\nname: bad\nblocks:\n  s: {type: selector, indices: " + indices + "}\n");
  };
  const std::string fraction = error("[0, 1.5]");
  EXPECT_EQ(fraction.rfind("test.yaml:4:32: error: block 's': 'indices' must be non-negative integers", 0), 0u)
      << fraction;
  EXPECT_NE(error("[-1]").find("non-negative"), std::string::npos);
  EXPECT_NE(error("[]").find("at least one"), std::string::npos) << error("[]");
}

TEST(Selector, InADiagram) {
  ResultTable table = simulate_text(R"(
rigflow: 1
name: pick
blocks:
  v: {type: constant, value: [5, 6, 7]}
  s: {type: selector, indices: [2, 1]}
wires: [v.out -> s.in]
log: [s.out]
simulation: {t_end: 1}
)");
  EXPECT_EQ(table.series("s.out[0]").back(), 7.0);
  EXPECT_EQ(table.series("s.out[1]").back(), 6.0);
}

}  // namespace
}  // namespace rigflow::testing
