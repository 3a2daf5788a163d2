// The demux block: consecutive parts in port order, widths from `widths` or `outputs`,
// feedthrough, and errors.
#include "blocks/math/demux.h"

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Demux, SplitsIntoConsecutiveParts) {
  Demux block({1, 3, 2});
  EXPECT_EQ(block.inputs()[0].width, 6);
  ASSERT_EQ(block.outputs().size(), 3u);
  EXPECT_EQ(block.outputs()[1].name, "out1");
  BlockEvaluator evaluator(block);
  Eigen::VectorXd in(6);
  in << 1, 2, 3, 4, 5, 6;
  evaluator.set_input(0, in);
  EXPECT_EQ(evaluator.output(0), Eigen::VectorXd::Constant(1, 1.0));
  Eigen::VectorXd middle(3), last(2);
  middle << 2, 3, 4;
  last << 5, 6;
  EXPECT_EQ(evaluator.output(1), middle);
  EXPECT_EQ(evaluator.output(2), last);
}

TEST(Demux, EveryOutputHasDirectFeedthrough) {
  Demux block({2, 2});
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
  EXPECT_TRUE(block.has_direct_feedthrough(1, 0));
}

TEST(Demux, WidthMismatchAndBadParametersAreErrors) {
  const std::string mismatch = load_error(R"(
rigflow: 1
name: bad
blocks:
  v: {type: constant, value: [1, 2, 3]}
  d: {type: demux, widths: [1, 1]}
wires: [v.out -> d.in]
)");
  EXPECT_NE(mismatch.find("width mismatch: v.out has width 3 but d.in has width 2"), std::string::npos) << mismatch;
  const std::string both = load_error("rigflow: 1\nname: bad\nblocks:\n  d: {type: demux, widths: [1], outputs: 1}\n");
  EXPECT_NE(both.find("give either 'widths' or 'outputs', not both"), std::string::npos) << both;
  EXPECT_THROW(Demux({2, -1}), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
