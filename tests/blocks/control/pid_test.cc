// The pid block against closed forms: the open-loop response to a constant error, a PI loop
// around an integrator, and the windup case (limits with no anti-windup, and with clamping) whose
// trajectories are derived by hand in the comments; the discrete forms against the sums each
// method makes of a constant error.
#include "blocks/control/pid.h"

#include <cmath>

#include "blocks/control/discrete_pid.h"
#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Pid, OpenLoopResponseToAConstantErrorIsTheSumOfItsTerms) {
  // r = 1, y = 0: u = Kp b + Ki t + Kd N c exp(-N t) (the filter state starts at 0).
  auto compiled = compile_text(R"(
rigflow: 1
name: pid_open_loop
blocks:
  r: {type: constant, value: 1}
  y: {type: constant, value: 0}
  c: {type: pid, Kp: 2, Ki: 3, Kd: 0.1, N: 20, b: 0.5}
wires: [r.out -> c.r, y.out -> c.y]
log: [c.u]
simulation:
  t_end: 1
  dt_out: 0.05
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const ResultTable table = simulate(*compiled);
  const auto u = table.series("c.u[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(u[r], 1.0 + 3.0 * t + 2.0 * std::exp(-20.0 * t), 1e-7) << "t = " << t;
  }
}

TEST(Pid, PiAroundAnIntegratorFollowsTheClosedLoopStepResponse) {
  // y' = u, u = 3 e + 2 integral(e): Y/R = (3 s + 2) / (s^2 + 3 s + 2) = (3 s + 2) / ((s + 1)(s + 2)).
  // The step response by partial fractions: y = 1 + exp(-t) - 2 exp(-2 t).
  auto compiled = compile_text(R"(
rigflow: 1
name: pi_loop
blocks:
  r: {type: constant, value: 1}
  c: {type: pid, Kp: 3, Ki: 2}
  plant: {type: integrator, x0: 0}
wires: [r.out -> c.r, plant.out -> c.y, c.u -> plant.in]
log: [plant.out]
simulation:
  t_end: 5
  dt_out: 0.1
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const ResultTable table = simulate(*compiled);
  const auto y = table.series("plant.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(y[r], 1.0 + std::exp(-t) - 2.0 * std::exp(-2.0 * t), 1e-7) << "t = " << t;
  }
}

// Kp as given, Ki = 1, u within [-0.5, 0.5], r = 2, plant y' = u from 0.
std::string windup_diagram(const std::string& anti_windup, double kp) {
  return R"(
rigflow: 1
name: windup
blocks:
  r: {type: constant, value: 2}
  c: {type: pid, Kp: )" +
         std::to_string(kp) + R"(, Ki: 1, lower: -0.5, upper: 0.5, anti_windup: )" + anti_windup + R"(}
  plant: {type: integrator, x0: 0}
wires: [r.out -> c.r, plant.out -> c.y, c.u -> plant.in]
log: [plant.out, c.u]
simulation:
  t_end: 10
  dt_out: 0.05
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)";
}

TEST(Pid, WithoutAntiWindupTheIntegralWindsUpAndReleasesLate) {
  // Saturated from the start: y = t/2, e = 2 - t/2, I = 2 t - t^2/4, v = 2 + 1.5 t - t^2/4, which
  // falls back to 0.5 at t^2 - 6 t - 6 = 0: t = 3 + sqrt(15), long after y passed r (at t = 4).
  const auto [table, events] = simulate_with_events(*compile_text(windup_diagram("none", 1.0)));
  const double release = 3.0 + std::sqrt(15.0);
  ASSERT_FALSE(events.empty());
  EXPECT_NEAR(events.front(), release, 1e-8);
  const auto y = table.series("plant.out[0]");
  for (int r = 0; r < table.rows() && table.times()[r] < release; ++r)
    EXPECT_NEAR(y[r], 0.5 * table.times()[r], 1e-8) << "t = " << table.times()[r];
}

TEST(Pid, ClampingStopsTheIntegralAndReleasesWhenTheLimitIsLeft) {
  // Kp = 2. Clamped from the start: I = 0, v = 2 e = 4 - t reaches 0.5 at t = 3.5 (y = 1.75,
  // e = 0.25), leaving the limit with v' = -Kp u + Ki e = -0.75 (a clean crossing). Then the loop
  // is linear: u = 2 e + I, I' = e, e' = -u, so e'' + 2 e' + e = 0 with e(3.5) = 0.25 and
  // e'(3.5) = -0.5: e = 0.25 (1 - s) exp(-s), s = t - 3.5, and u = -e' = (0.5 - 0.25 s) exp(-s),
  // whose least value (at s = 3) is -0.25 exp(-3): within the limits.
  const auto [table, events] = simulate_with_events(*compile_text(windup_diagram("clamping", 2.0)));
  ASSERT_FALSE(events.empty());
  EXPECT_NEAR(events.front(), 3.5, 1e-8);
  const auto y = table.series("plant.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r], s = t - 3.5;
    const double expected = t <= 3.5 ? 0.5 * t : 2.0 - 0.25 * (1.0 - s) * std::exp(-s);
    EXPECT_NEAR(y[r], expected, 1e-7) << "t = " << t;
  }
}

TEST(Pid, TrackingPullsTheOutputToTheTrackedCommand) {
  // Kp = 0, Ki = 0: u = I, I' = Kt (track - u), so u = track (1 - exp(-Kt t)).
  auto compiled = compile_text(R"(
rigflow: 1
name: tracking
blocks:
  zero: {type: constant, value: 0}
  applied: {type: constant, value: 0.7}
  c: {type: pid, Kp: 0, Ki: 0, tracking: true, Kt: 4}
wires: [zero.out -> c.r, zero.out -> c.y, applied.out -> c.track]
log: [c.u]
simulation:
  t_end: 1
  dt_out: 0.1
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const ResultTable table = simulate(*compiled);
  const auto u = table.series("c.u[0]");
  for (int r = 0; r < table.rows(); ++r)
    EXPECT_NEAR(u[r], 0.7 * (1.0 - std::exp(-4.0 * table.times()[r])), 1e-7) << r;
  EXPECT_FALSE(compiled->diagram().block(compiled->diagram().block_index("c")).has_direct_feedthrough(0, 2));
}

// The discrete controller's outputs at samples 0..n-1 for a constant error e = 1 (r = 1, y = 0).
std::vector<double> discrete_outputs(const PidSettings& settings, int n) {
  DiscretePid block(settings);
  BlockEvaluator evaluator(block);
  evaluator.set_input(Pid::kSetpoint, vec({1.0}));
  evaluator.set_input(Pid::kMeasurement, vec({0.0}));
  std::vector<double> u;
  for (int k = 0; k < n; ++k) {
    u.push_back(evaluator.output(0)[0]);
    evaluator.update_discrete_state();
  }
  return u;
}

TEST(DiscretePid, EachMethodSumsAConstantErrorAsItsRuleSays) {
  PidSettings s;
  s.Kp = 0.5;
  s.Ki = 2.0;
  s.period = 0.1;
  // Ki T = 0.2 per sample: forward Euler has k samples at sample k, backward k + 1, Tustin k + 1/2.
  for (const auto& [method, offset] : {std::pair{DiscreteMethod::kForwardEuler, 0.0},
                                       std::pair{DiscreteMethod::kBackwardEuler, 1.0},
                                       std::pair{DiscreteMethod::kTustin, 0.5}}) {
    s.integrator_method = method;
    const std::vector<double> u = discrete_outputs(s, 6);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(u[k], 0.5 + 0.2 * (k + offset), 1e-12) << "k = " << k;
  }
}

TEST(DiscretePid, TheDerivativeFilterDecaysWithItsMethodsPole) {
  PidSettings s;
  s.Kp = 0.0;
  s.Kd = 0.05;
  s.N = 40.0;
  s.period = 0.01;  // h = N T = 0.4
  // A constant error: D[k] = Kd N p^k for forward Euler (p = 1 - h), Kd N / (1 + h) p^k for backward
  // Euler (p = 1 / (1 + h)), and Kd N / (1 + h/2) p^k for Tustin (p = (1 - h/2) / (1 + h/2)).
  const double h = 0.4, KdN = 2.0;
  struct Case {
    DiscreteMethod method;
    double first, pole;
  };
  for (const Case& c : {Case{DiscreteMethod::kForwardEuler, KdN, 1 - h}, Case{DiscreteMethod::kBackwardEuler, KdN / (1 + h), 1 / (1 + h)},
                        Case{DiscreteMethod::kTustin, KdN / (1 + h / 2), (1 - h / 2) / (1 + h / 2)}}) {
    s.filter_method = c.method;
    const std::vector<double> u = discrete_outputs(s, 8);
    for (int k = 0; k < 8; ++k) EXPECT_NEAR(u[k], c.first * std::pow(c.pole, k), 1e-12) << "k = " << k;
  }
}

TEST(Pid, RefusesBadSettingsAtTheKey) {
  EXPECT_NE(load_error("rigflow: 1\nname: p\nblocks:\n  c: {type: pid, anti_windup: clamping}\n")
                .find("'anti_windup' needs output limits"),
            std::string::npos);
  EXPECT_NE(load_error("rigflow: 1\nname: p\nblocks:\n  c: {type: pid, integrator_method: tustin}\n")
                .find("needs a 'period'"),
            std::string::npos);
  EXPECT_NE(load_error("rigflow: 1\nname: p\nblocks:\n  c: {type: pid, lower: 1, upper: -1}\n")
                .find("'lower' must be below 'upper'"),
            std::string::npos);
  PidSettings s;
  s.Kd = 1.0;
  s.N = 300.0;
  s.period = 0.01;  // N T = 3: forward Euler's filter would be unstable
  EXPECT_THROW(DiscretePid{s}, std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
