// The repeating_sequence block: values at and between breakpoints, the repetition, every
// breakpoint located as an event, and the integral over a run against the trapezoid areas.
#include "blocks/sources/repeating_sequence.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(RepeatingSequence, InterpolatesAndRepeats) {
  const RepeatingSequence block(vec({0.0, 1.0, 3.0}), vec({0.0, 2.0, -2.0}));
  BlockEvaluator evaluator(block);
  struct SampleCase {
    double t, value;
  };
  // Period 3: up from 0 to 2 in 1 s, down to -2 in 2 s, then back to 0 at once.
  for (const SampleCase& c : {SampleCase{0.0, 0.0}, SampleCase{0.5, 1.0}, SampleCase{1.0, 2.0}, SampleCase{2.0, 0.0},
                              SampleCase{2.5, -1.0}, SampleCase{3.0, 0.0}, SampleCase{3.25, 0.5}, SampleCase{7.0, 2.0},
                              SampleCase{300.5, 1.0}}) {
    evaluator.set_time(c.t);
    evaluator.update_modes();
    EXPECT_NEAR(evaluator.output(0)[0], c.value, 1e-12) << "t = " << c.t;
  }
}

TEST(RepeatingSequence, BreakpointsAreLocatedExactlyInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: sequence
blocks:
  u: {type: repeating_sequence, times: [0, 0.2, 0.5], values: [1, 3, 0]}
  area: {type: integrator, x0: 0}
wires: [u.out -> area.in]
log: [u.out, area.out]
simulation:
  t_end: 1.2
  dt_out: 0.1
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {0.2, 0.5, 0.7, 1.0, 1.2}, 1e-10);  // 1.2 is t_end
  // One period's area: (1 + 3)/2 * 0.2 + (3 + 0)/2 * 0.3 = 0.85.
  const auto area = table.series("area.out[0]");
  const auto within_period = [](double tau) {  // the area from the period's start to tau
    if (tau <= 0.2) return tau * (1.0 + (1.0 + 10.0 * tau)) / 2.0;
    const double v = 3.0 - 10.0 * (tau - 0.2);
    return 0.4 + (tau - 0.2) * (3.0 + v) / 2.0;
  };
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const double periods = std::floor(t / 0.5 + 1e-12);
    EXPECT_NEAR(area[r], 0.85 * periods + within_period(t - 0.5 * periods), 1e-9) << "t = " << t;
  }
}

TEST(RepeatingSequence, RefusesBadBreakpoints) {
  EXPECT_THROW(RepeatingSequence(vec({0.0, 1.0, 1.0}), vec({0, 1, 2})), std::invalid_argument);
  EXPECT_THROW(RepeatingSequence(vec({0.5, 1.0}), vec({0, 1})), std::invalid_argument);
  EXPECT_THROW(RepeatingSequence(vec({0.0, 1.0}), vec({0, 1, 2})), std::invalid_argument);
  EXPECT_THROW(RepeatingSequence(vec({0.0}), vec({0})), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
