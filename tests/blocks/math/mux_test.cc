// The mux block: stacking in port order, port widths from `widths` or `inputs`, feedthrough,
// errors for bad parameters, and a mux -> demux round trip in a diagram.
#include "blocks/math/mux.h"

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Mux, StacksInputsInPortOrder) {
  Mux block({2, 1, 3});
  ASSERT_EQ(block.inputs().size(), 3u);
  EXPECT_EQ(block.inputs()[2].name, "in2");
  EXPECT_EQ(block.outputs()[0].width, 6);
  BlockEvaluator evaluator(block);
  Eigen::VectorXd a(2), b(1), c(3), expected(6);
  a << 1, 2;
  b << 3;
  c << 4, 5, 6;
  evaluator.set_input(0, a);
  evaluator.set_input(1, b);
  evaluator.set_input(2, c);
  expected << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(evaluator.output(0), expected);
}

TEST(Mux, HasDirectFeedthroughFromEveryInput) {
  Mux block({1, 2});
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
  EXPECT_TRUE(block.has_direct_feedthrough(0, 1));
}

TEST(Mux, RoundTripThroughDemuxInADiagram) {
  ResultTable table = simulate_text(R"(
rigflow: 1
name: round_trip
blocks:
  t: {type: clock}
  w: {type: constant, value: [10, 20]}
  stack: {type: mux, widths: [1, 2]}
  split: {type: demux, outputs: 3}
  scalars: {type: mux, inputs: 3}
wires:
  - t.out -> stack.in0
  - w.out -> stack.in1
  - stack.out -> split.in
  - split.out2 -> scalars.in0
  - split.out0 -> scalars.in1
  - split.out1 -> scalars.in2
log: [scalars.out]
simulation: {t_end: 1, dt_out: 0.25}
)");
  for (int r = 0; r < table.rows(); ++r) {
    EXPECT_EQ(table.value(r, table.column("scalars.out[0]")), 20.0);
    EXPECT_EQ(table.value(r, table.column("scalars.out[1]")), table.times()[r]);
    EXPECT_EQ(table.value(r, table.column("scalars.out[2]")), 10.0);
  }
}

TEST(Mux, BadParametersAreClearErrors) {
  auto error = [](const std::string& parameters) {
    return load_error("rigflow: 1\nname: bad\nblocks:\n  m: {type: mux, " + parameters + "}\n");
  };
  const std::string both = error("widths: [1], inputs: 2");
  EXPECT_EQ(both.rfind("test.yaml:4:39: error: block 'm': give either 'widths' or 'inputs'", 0), 0u) << both;
  EXPECT_NE(error("widths: [1, 1.5]").find("'widths' must be positive integers, element 1"), std::string::npos);
  EXPECT_NE(error("widths: [0]").find("'widths' must be positive integers"), std::string::npos);
  EXPECT_NE(error("inputs: 0").find("'inputs' must be at least 1"), std::string::npos);
  // Without either, two scalar inputs.
  const std::string unfed = error("inputs: 2");
  EXPECT_NE(unfed.find("m.in0 is not connected"), std::string::npos) << unfed;
  EXPECT_THROW(Mux(std::vector<int>{}), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
