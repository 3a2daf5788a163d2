// switch: each criterion below, at and above the threshold, a control per element, and a
// simulation in which the output is t while sin t > 1/2 and 0 otherwise, whose switch-over times
// and integral are the analytic ones.
#include "blocks/routing/switch.h"

#include <algorithm>
#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

double switched(Switch::Criterion criterion, double control) {
  Switch block(criterion, 0.5);
  block.resolve_widths({1, 1, 1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(Switch::kIn1, vec({10.0}));
  evaluator.set_input(Switch::kControl, vec({control}));
  evaluator.set_input(Switch::kIn2, vec({20.0}));
  evaluator.update_modes();
  return evaluator.output(0)[0];
}

TEST(Switch, EachCriterionBelowAtAndAbove) {
  EXPECT_EQ(switched(Switch::Criterion::kGreaterEqual, 0.4), 20.0);
  EXPECT_EQ(switched(Switch::Criterion::kGreaterEqual, 0.5), 10.0);
  EXPECT_EQ(switched(Switch::Criterion::kGreaterEqual, 0.6), 10.0);
  EXPECT_EQ(switched(Switch::Criterion::kGreater, 0.4), 20.0);
  EXPECT_EQ(switched(Switch::Criterion::kGreater, 0.5), 20.0);
  EXPECT_EQ(switched(Switch::Criterion::kGreater, 0.6), 10.0);
  EXPECT_EQ(switched(Switch::Criterion::kNotEqual, 0.4), 10.0);
  EXPECT_EQ(switched(Switch::Criterion::kNotEqual, 0.5), 20.0);
  EXPECT_EQ(switched(Switch::Criterion::kNotEqual, 0.6), 10.0);
}

TEST(Switch, AVectorControlChoosesPerElement) {
  Switch block(Switch::Criterion::kGreaterEqual, 0.0);
  block.resolve_widths({3, 3, 3});
  ASSERT_EQ(block.num_zero_crossings(), 3);
  BlockEvaluator evaluator(block);
  evaluator.set_input(Switch::kIn1, vec({1, 2, 3}));
  evaluator.set_input(Switch::kControl, vec({-1, 0, 1}));
  evaluator.set_input(Switch::kIn2, vec({-1, -2, -3}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0), vec({-1, 2, 3}));
  EXPECT_THROW(block.resolve_widths({3, 2, 3}), std::invalid_argument);
  Switch other(Switch::Criterion::kGreater, 0.0);
  EXPECT_THROW(other.resolve_widths({3, 1, 2}), std::invalid_argument);
}

TEST(Switch, ChoiceIsFrozenUntilTheEvent) {
  Switch block(Switch::Criterion::kGreater, 0.0);
  block.resolve_widths({1, 1, 1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(Switch::kIn1, vec({1.0}));
  evaluator.set_input(Switch::kControl, vec({-1.0}));
  evaluator.set_input(Switch::kIn2, vec({2.0}));
  evaluator.update_modes();
  evaluator.set_input(Switch::kControl, vec({1.0}));
  EXPECT_EQ(evaluator.output(0)[0], 2.0);
  EXPECT_GT(evaluator.zero_crossings()[0], 0.0);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 1.0);
}

// The integral of (t if sin t > 1/2 else 0) over [0, t], t < 13 pi / 6.
double integral_of_switched(double t) {
  const double t1 = M_PI / 6, t2 = 5 * M_PI / 6;
  const double s = std::clamp(t, t1, t2);
  return (s * s - t1 * t1) / 2;
}

TEST(Switch, SwitchOversAreLocatedInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: switched
blocks:
  time:  {type: clock}
  zero:  {type: constant, value: 0}
  ctl:   {type: sine, frequency: 1/(2*pi)}
  sw:    {type: switch, criterion: ">", threshold: 0.5}
  area:  {type: integrator, x0: 0}
wires:
  - time.out -> sw.in1
  - ctl.out -> sw.control
  - zero.out -> sw.in2
  - sw.out -> area.in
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
    EXPECT_NEAR(area[r], integral_of_switched(table.times()[r]), 1e-8) << "t = " << table.times()[r];
}

TEST(Switch, UnknownCriterionIsAnError) {
  const std::string error = load_error("rigflow: 1\nname: bad\nblocks:\n  s: {type: switch, criterion: \"<\"}\n");
  EXPECT_EQ(error.rfind("test.yaml:4:32: error: block 's': 'criterion' must be one of >=, >, !=, got '<'", 0), 0u)
      << error;
}

}  // namespace
}  // namespace rigflow::testing
