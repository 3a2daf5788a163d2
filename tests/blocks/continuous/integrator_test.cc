// The integrator block: derivative = input, output = state, no direct feedthrough; with
// limits, the modes and zero crossings at a limit, and a simulation in which reaching and
// leaving each limit happen at the analytic times.
#include "blocks/continuous/integrator.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Integrator, DerivativeIsTheInputAndOutputIsTheState) {
  Integrator block(vec({1.0, -2.0}));
  EXPECT_EQ(block.num_states(), 2);
  EXPECT_EQ(block.num_zero_crossings(), 0);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({3.0, 0.5}));
  EXPECT_EQ(evaluator.derivatives(), vec({3.0, 0.5}));
  EXPECT_EQ(evaluator.output(0), vec({1.0, -2.0}));
  evaluator.set_state(vec({7.0, 8.0}));
  EXPECT_EQ(evaluator.output(0), vec({7.0, 8.0}));
}

TEST(Integrator, HasNoDirectFeedthrough) {
  EXPECT_FALSE(Integrator(vec({0.0})).has_direct_feedthrough(0, 0));
  EXPECT_FALSE(Integrator(vec({0.0}), -1.0, 1.0).has_direct_feedthrough(0, 0));
}

TEST(Integrator, HeldAtTheUpperLimitWhilePushedOutward) {
  Integrator block(vec({0.0}), -1.0, 1.0);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({2.0}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 0) << "free inside the limits";
  const Eigen::VectorXd free = evaluator.zero_crossings();
  EXPECT_GT(free[0], 0.0);
  EXPECT_GT(free[1], 0.0);
  // The state crosses the upper limit: z[1] = upper - x changes sign.
  evaluator.set_state(vec({1.0 + 1e-12}));
  EXPECT_LT(evaluator.zero_crossings()[1], 0.0);
  evaluator.update_modes();
  EXPECT_NE(evaluator.modes()[0], 0) << "held at the limit";
  EXPECT_EQ(evaluator.state()[0], 1.0) << "put back on the limit";
  EXPECT_EQ(evaluator.derivatives()[0], 0.0);
  EXPECT_GT(evaluator.zero_crossings()[1], 0.0);
  // The input turns inward: the held mode's zero crossing changes sign and the mode frees.
  evaluator.set_input(0, vec({-1e-9}));
  EXPECT_LT(evaluator.zero_crossings()[1], 0.0);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 0);
  EXPECT_EQ(evaluator.derivatives()[0], -1e-9);
}

TEST(Integrator, HeldAtTheLowerLimitWhilePushedOutward) {
  Integrator block(vec({-1.0}), -1.0, 1.0);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({-3.0}));
  evaluator.update_modes();
  EXPECT_NE(evaluator.modes()[0], 0);
  EXPECT_EQ(evaluator.derivatives()[0], 0.0);
  const double held = evaluator.zero_crossings()[0];
  evaluator.set_input(0, vec({3.0}));
  const double leaving = evaluator.zero_crossings()[0];
  EXPECT_NE(held, 0.0);
  EXPECT_NE(held > 0.0, leaving > 0.0) << "the leaving crossing changes sign: " << held << " -> " << leaving;
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 0);
  EXPECT_EQ(evaluator.derivatives()[0], 3.0);
}

TEST(Integrator, BadLimitsAreErrors) {
  EXPECT_THROW(Integrator(vec({2.0}), -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Integrator(vec({0.0}), 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Integrator(Eigen::VectorXd(0)), std::invalid_argument);
  const std::string error =
      load_error("rigflow: 1\nname: bad\nblocks:\n  y: {type: integrator, x0: 3, upper: 2}\n");
  EXPECT_EQ(error.rfind("test.yaml:4:3: error: block 'y': 'x0' lies outside [lower, upper]", 0), 0u) << error;
}

// x' = cos t, x(0) = 0, held in [-1/2, 1/2]. Free, x = sin t reaches 1/2 at pi/6; held until
// cos t < 0 at pi/2; falls as sin t - 1/2 to -1/2 at pi; held until cos t > 0 at 3pi/2; rises as
// sin t + 1/2 to 1/2 at 2pi; held until 5pi/2.
double limited_integral_of_cosine(double t) {
  if (t < M_PI / 6) return std::sin(t);
  if (t < M_PI / 2) return 0.5;
  if (t < M_PI) return std::sin(t) - 0.5;
  if (t < 1.5 * M_PI) return -0.5;
  if (t < 2 * M_PI) return std::sin(t) + 0.5;
  return 0.5;
}

TEST(Integrator, ReachingAndLeavingLimitsAreLocatedInASimulation) {
  auto compiled = compile_text(R"(
rigflow: 1
name: limited
blocks:
  drive: {type: sine, frequency: 1/(2*pi), phase: pi/2}
  y: {type: integrator, x0: 0, lower: -0.5, upper: 0.5}
wires: [drive.out -> y.in]
log: [y.out]
simulation:
  t_end: 7
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  // Reaching a limit is located where the state meets it: to the solver's tolerance on the state
  // (divided by the rate there, about 1). Leaving is where the input changes sign.
  expect_events_near(events, {M_PI / 6, M_PI / 2, M_PI, 1.5 * M_PI, 2 * M_PI}, 1e-8);
  const auto y = table.series("y.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(y[r], limited_integral_of_cosine(t), 1e-8) << "t = " << t;
    EXPECT_LE(y[r], 0.5);
    EXPECT_GE(y[r], -0.5);
  }
}

}  // namespace
}  // namespace rigflow::testing
