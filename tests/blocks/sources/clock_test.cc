// The clock block: outputs the time given to it, has no inputs, and in a simulation integrates
// to t^2/2.
#include "blocks/sources/clock.h"

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Clock, OutputsTheTime) {
  Clock block;
  BlockEvaluator evaluator(block);
  for (double t : {0.0, 1.25, -3.0, 1e6}) {
    evaluator.set_time(t);
    EXPECT_EQ(evaluator.output(0)[0], t);
  }
}

TEST(Clock, HasNoInputsSoNoFeedthrough) {
  Clock block;
  EXPECT_TRUE(block.inputs().empty());
  EXPECT_EQ(block.outputs()[0].width, 1);
}

TEST(Clock, InASimulation) {
  ResultTable table = simulate_text(R"(
rigflow: 1
name: clock
blocks:
  t: {type: clock}
  area: {type: integrator, x0: 0}
wires: [t.out -> area.in]
log: [t.out, area.out]
simulation:
  t_start: 1
  t_end: 3
  dt_out: 0.1
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  ASSERT_GT(table.rows(), 10);
  const auto t = table.series("t.out[0]"), area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    EXPECT_EQ(t[r], table.times()[r]);
    const double time = table.times()[r];
    EXPECT_NEAR(area[r], (time * time - 1.0) / 2.0, 1e-9) << "t = " << time;
  }
}

}  // namespace
}  // namespace rigflow::testing
