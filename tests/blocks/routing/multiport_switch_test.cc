// multiport_switch: the control rounded to a one-based index and clipped, the frozen choice, and a
// simulation driven by a ramp whose switch-overs (at 1.5 and 2.5) and integral are the analytic
// ones.
#include "blocks/routing/multiport_switch.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(MultiportSwitch, ControlIsRoundedToAOneBasedIndexAndClipped) {
  MultiportSwitch block(3);
  block.resolve_widths({1, 2, 2, 2});
  EXPECT_EQ(block.outputs()[0].width, 2);
  BlockEvaluator evaluator(block);
  evaluator.set_input(1, vec({1, -1}));
  evaluator.set_input(2, vec({2, -2}));
  evaluator.set_input(3, vec({3, -3}));
  // By hand: round, ties away from zero, then clip to [1, 3].
  for (const auto& [control, index] : {std::pair{-4.0, 1.0}, std::pair{0.2, 1.0}, std::pair{1.49, 1.0},
                                       std::pair{1.5, 2.0}, std::pair{2.4, 2.0}, std::pair{2.5, 3.0},
                                       std::pair{7.0, 3.0}}) {
    evaluator.set_input(0, vec({control}));
    evaluator.update_modes();
    EXPECT_EQ(evaluator.output(0), vec({index, -index})) << "control = " << control;
  }
  EXPECT_THROW(block.resolve_widths({1, 2, 3, 2}), std::invalid_argument);
}

TEST(MultiportSwitch, ChoiceIsFrozenUntilTheEvent) {
  MultiportSwitch block(2);
  block.resolve_widths({1, 1, 1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(1, vec({10.0}));
  evaluator.set_input(2, vec({20.0}));
  evaluator.set_input(0, vec({1.0}));
  evaluator.update_modes();
  const Eigen::VectorXd first = evaluator.zero_crossings();
  EXPECT_EQ(first[0], 1.0);  // in1 has no lower edge
  EXPECT_LT(first[1], 0.0);
  evaluator.set_input(0, vec({1.7}));
  EXPECT_EQ(evaluator.output(0)[0], 10.0);
  EXPECT_GT(evaluator.zero_crossings()[1], 0.0);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 20.0);
  EXPECT_EQ(evaluator.zero_crossings()[1], -1.0);  // in2 (the last) has no upper edge
}

// The integral of in1 = 10, in2 = 20, in3 = 30 chosen by a control t.
double integral_of_choice(double t) {
  if (t < 1.5) return 10 * t;
  if (t < 2.5) return 15 + 20 * (t - 1.5);
  return 35 + 30 * (t - 2.5);
}

TEST(MultiportSwitch, SwitchOversAreLocatedInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: choose
blocks:
  time:  {type: clock}
  a:     {type: constant, value: 10}
  b:     {type: constant, value: 20}
  c:     {type: constant, value: 30}
  pick:  {type: multiport_switch, inputs: 3}
  area:  {type: integrator, x0: 0}
wires:
  - time.out -> pick.control
  - a.out -> pick.in1
  - b.out -> pick.in2
  - c.out -> pick.in3
  - pick.out -> area.in
log: [area.out]
simulation:
  t_end: 4
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {1.5, 2.5}, 1e-9);
  const auto area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r)
    EXPECT_NEAR(area[r], integral_of_choice(table.times()[r]), 1e-8) << "t = " << table.times()[r];
}

TEST(MultiportSwitch, NoDataInputsIsAnError) {
  const std::string error = load_error("rigflow: 1\nname: bad\nblocks:\n  m: {type: multiport_switch, inputs: 0}\n");
  EXPECT_EQ(error.rfind("test.yaml:4:39: error: block 'm': 'inputs' must be between 1 and 1000", 0), 0u) << error;
}

}  // namespace
}  // namespace rigflow::testing
