// The product block: products and quotients per element, width-1 inputs applied to every
// element, feedthrough, and clear errors for bad ops and mismatched widths.
#include "blocks/math/product.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Product, MultipliesAndDividesElementByElement) {
  Product block("**/");
  block.resolve_widths({2, 2, 2});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({2.0, -3.0}));
  evaluator.set_input(1, vec({5.0, 4.0}));
  evaluator.set_input(2, vec({4.0, -0.5}));
  EXPECT_EQ(evaluator.output(0), vec({2.5, 24.0}));
}

TEST(Product, LeadingDivisionIsAReciprocal) {
  Product block("/");
  block.resolve_widths({3});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({2.0, -4.0, 0.5}));
  EXPECT_EQ(evaluator.output(0), vec({0.5, -0.25, 2.0}));
}

TEST(Product, ScalarInputScalesEveryElement) {
  Product block("*/");
  block.resolve_widths({3, 1});
  EXPECT_EQ(block.outputs()[0].width, 3);
  EXPECT_EQ(block.inputs()[1].width, 1);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({1.0, 2.0, 3.0}));
  evaluator.set_input(1, vec({2.0}));
  EXPECT_EQ(evaluator.output(0), vec({0.5, 1.0, 1.5}));
}

TEST(Product, HasDirectFeedthroughFromEveryInput) {
  Product block("*/*");
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(block.has_direct_feedthrough(0, i));
}

TEST(Product, InADiagram) {
  // x * y / z with a sine and a clock: compared with the formula at every output time.
  ResultTable table = simulate_text(R"(
rigflow: 1
name: product
blocks:
  x: {type: sine, amplitude: 2, frequency: 0.5}
  y: {type: clock}
  z: {type: constant, value: 4}
  p: {type: product, ops: "**/"}
wires: [x.out -> p.in0, y.out -> p.in1, z.out -> p.in2]
log: [p.out]
simulation: {t_end: 2, dt_out: 0.1}
)");
  const auto p = table.series("p.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(p[r], 2.0 * std::sin(M_PI * t) * t / 4.0, 1e-14) << "t = " << t;
  }
}

TEST(Product, BadOpsAndWidthsAreClearErrors) {
  EXPECT_THROW(Product(""), std::invalid_argument);
  EXPECT_THROW(Product("*+"), std::invalid_argument);
  const std::string mismatch = load_error(R"(
rigflow: 1
name: bad
blocks:
  a: {type: constant, value: [1, 2]}
  b: {type: constant, value: [1, 2, 3]}
  p: {type: product}
wires: [a.out -> p.in0, b.out -> p.in1]
)");
  // At the wire whose width differs from in0's (line 8, column 25: b.out), naming both wires.
  EXPECT_NE(mismatch.find("the wires: b.out (width 3) -> p.in1, a.out (width 2) -> p.in0"), std::string::npos) << mismatch;
  EXPECT_EQ(mismatch.rfind("test.yaml:8:25: error: block 'p': inputs of a product must have one width", 0), 0u)
      << mismatch;
  const std::string bad_op = load_error("rigflow: 1\nname: bad\nblocks:\n  p: {type: product, ops: \"*x\"}\n");
  EXPECT_NE(bad_op.find("'ops' may only contain * and /, got 'x'"), std::string::npos) << bad_op;
}

}  // namespace
}  // namespace rigflow::testing
