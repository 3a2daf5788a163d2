// min_max: the extreme element of one input or of several inputs element by element, ties that
// keep the current choice, and a simulation of max(sin t, 1/2) whose switch-over times and
// integral are the analytic ones.
#include "blocks/math/min_max.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(MinMax, ExtremeOfTheElementsOfOneInput) {
  for (const auto& [function, expected] : {std::pair{MinMax::Function::kMax, 7.0}, std::pair{MinMax::Function::kMin, -1.0}}) {
    MinMax block(function, 1);
    block.resolve_widths({4});
    EXPECT_EQ(block.outputs()[0].width, 1);
    EXPECT_EQ(block.num_zero_crossings(), 4);
    BlockEvaluator evaluator(block);
    evaluator.set_input(0, vec({3.0, -1.0, 7.0, 2.0}));
    evaluator.update_modes();
    EXPECT_EQ(evaluator.output(0)[0], expected);
  }
}

TEST(MinMax, ExtremeOfSeveralInputsElementByElement) {
  MinMax largest(MinMax::Function::kMax, 3), smallest(MinMax::Function::kMin, 3);
  for (MinMax* block : {&largest, &smallest}) {
    block->resolve_widths({2, 2, 2});
    ASSERT_EQ(block->outputs()[0].width, 2);
    ASSERT_EQ(block->num_modes(), 2);
  }
  BlockEvaluator high(largest), low(smallest);
  for (BlockEvaluator* evaluator : {&high, &low}) {
    evaluator->set_input(0, vec({1.0, 5.0}));
    evaluator->set_input(1, vec({4.0, 2.0}));
    evaluator->set_input(2, vec({0.0, 6.0}));
    evaluator->update_modes();
  }
  EXPECT_EQ(high.output(0), vec({4.0, 6.0}));
  EXPECT_EQ(low.output(0), vec({0.0, 2.0}));
  EXPECT_THROW(largest.resolve_widths({2, 3, 2}), std::invalid_argument);
}

TEST(MinMax, ATieKeepsTheCurrentChoiceAndANewLeaderCrosses) {
  MinMax block(MinMax::Function::kMax, 2);
  block.resolve_widths({1, 1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({1.0}));
  evaluator.set_input(1, vec({0.0}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 0);
  EXPECT_LT(evaluator.zero_crossings()[1], 0.0);
  evaluator.set_input(1, vec({1.0}));  // a tie
  EXPECT_EQ(evaluator.zero_crossings()[1], -1.0);  // not yet a crossing
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 0);
  evaluator.set_input(1, vec({1.5}));
  EXPECT_EQ(evaluator.output(0)[0], 1.0);  // frozen until the event
  EXPECT_GT(evaluator.zero_crossings()[1], 0.0);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 1.5);
}

// The integral of max(sin s, 1/2) over [0, t], t < 13 pi / 6.
double integral_of_max(double t) {
  const double t1 = M_PI / 6, t2 = 5 * M_PI / 6;
  if (t < t1) return 0.5 * t;
  if (t < t2) return 0.5 * t1 + std::cos(t1) - std::cos(t);
  return 0.5 * t1 + std::cos(t1) - std::cos(t2) + 0.5 * (t - t2);
}

TEST(MinMax, SwitchOversAreLocatedInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: max_sine
blocks:
  drive: {type: sine, frequency: 1/(2*pi)}
  half:  {type: constant, value: 0.5}
  top:   {type: min_max, function: max, inputs: 2}
  area:  {type: integrator, x0: 0}
wires:
  - drive.out -> top.in0
  - half.out -> top.in1
  - top.out -> area.in
log: [area.out]
simulation:
  t_end: 6
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {M_PI / 6, 5 * M_PI / 6}, 1e-9);
  const auto area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r)
    EXPECT_NEAR(area[r], integral_of_max(table.times()[r]), 1e-8) << "t = " << table.times()[r];
}

TEST(MinMax, UnknownFunctionIsAnError) {
  const std::string error = load_error("rigflow: 1\nname: bad\nblocks:\n  m: {type: min_max, function: mean}\n");
  EXPECT_NE(error.find("'function' must be min or max, got 'mean'"), std::string::npos) << error;
  const std::string none = load_error("rigflow: 1\nname: bad\nblocks:\n  m: {type: min_max, function: min, inputs: 0}\n");
  EXPECT_NE(none.find("'inputs' must be between 1 and 1000"), std::string::npos) << none;
}

}  // namespace
}  // namespace rigflow::testing
