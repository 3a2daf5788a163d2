// The rate limiter against closed forms. With the catch-up slope v = (in - out) / tau:
//  - a step of height H from 0 rises at `rising` R until v falls back to R, where H - R t = R tau,
//    t1 = H / R - tau, then follows the lag: out = H - R tau exp(-(t - t1) / tau);
//  - a step down falls at `falling` in the same way;
//  - a ramp slower than the limits is followed with the lag of a first-order filter,
//    out = s (t - tau) + s tau exp(-t / tau), and no limit engages.
#include "blocks/math/rate_limiter.h"

#include <cmath>
#include <functional>
#include <string>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

void expect_series(const ResultTable& table, const std::string& label, const std::function<double(double)>& exact,
                   double tolerance) {
  const auto values = table.series(label);
  ASSERT_EQ(static_cast<int>(values.size()), table.rows());
  for (int r = 0; r < table.rows(); ++r)
    EXPECT_NEAR(values[r], exact(table.times()[r]), tolerance) << label << " at t = " << table.times()[r];
}

std::string diagram(const std::string& source, const std::string& limiter, double t_end) {
  return "rigflow: 1\nname: rate_limiter_test\nblocks:\n  u: " + source + "\n  r: " + limiter +
         "\nwires: [u.out -> r.in]\nlog: [r.out]\nsimulation:\n  t_end: " + std::to_string(t_end) +
         "\n  dt_out: 0.01\n  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}\n";
}

TEST(RateLimiter, ClimbsAStepAtTheRisingLimitThenFollowsTheLag) {
  const double H = 1.0, R = 2.0, tau = 0.01, t1 = H / R - tau;
  auto compiled = compile_text(diagram("{type: constant, value: 1}",
                                       "{type: rate_limiter, rising: 2, time_constant: 0.01}", 1.0));
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {t1}, 1e-8);
  expect_series(table, "r.out[0]", [&](double t) { return t <= t1 ? R * t : H - R * tau * std::exp(-(t - t1) / tau); },
                1e-7);
}

TEST(RateLimiter, FallsAStepDownAtTheFallingLimit) {
  // From 3 (its `initial`) the step to -1 at ts is followed at F = -4 until -1 - out = F tau:
  // t1 = ts + (-1 - 3) / F - tau.
  const double F = -4.0, tau = 0.02, ts = 0.1, from = 3.0, to = -1.0;
  const double t1 = ts + (to - from) / F - tau;
  auto compiled = compile_text(diagram("{type: step, time: 0.1, before: 3, after: -1}",
                                       "{type: rate_limiter, rising: 1, falling: -4, time_constant: 0.02, initial: 3}",
                                       1.5));
  const auto [table, events] = simulate_with_events(*compiled);
  // The step's own event at ts, then the release of the falling limit.
  expect_events_near(events, {ts, t1}, 1e-8);
  expect_series(table, "r.out[0]",
                [&](double t) {
                  if (t <= ts) return from;
                  if (t <= t1) return from + F * (t - ts);
                  return to - F * tau * std::exp(-(t - t1) / tau);
                },
                1e-7);
}

TEST(RateLimiter, FollowsASlowRampWithTheLagAndNoEvent) {
  const double s = 0.5, tau = 0.05;
  auto compiled = compile_text(R"(
rigflow: 1
name: rate_limiter_ramp
blocks:
  t: {type: clock}
  u: {type: gain, k: 0.5}
  r: {type: rate_limiter, rising: 1, falling: -1, time_constant: 0.05}
wires: [t.out -> u.in, u.out -> r.in]
log: [r.out]
simulation:
  t_end: 1
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  EXPECT_TRUE(events.empty());
  expect_series(table, "r.out[0]", [&](double t) { return s * (t - tau) + s * tau * std::exp(-t / tau); }, 1e-7);
}

TEST(RateLimiter, ModesFollowTheCatchUpSlope) {
  RateLimiter block(2.0, -3.0, 0.1, 0.0);
  block.resolve_widths({3});
  BlockEvaluator evaluator(block);
  // State 0: v = in / 0.1 is 5 (above 2), -4 (below -3), 1 (inside).
  evaluator.set_input(0, vec({0.5, -0.4, 0.1}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], RateLimiter::kRising);
  EXPECT_EQ(evaluator.modes()[1], RateLimiter::kFalling);
  EXPECT_EQ(evaluator.modes()[2], RateLimiter::kTracking);
  const Eigen::VectorXd dx = evaluator.derivatives();
  EXPECT_DOUBLE_EQ(dx[0], 2.0);
  EXPECT_DOUBLE_EQ(dx[1], -3.0);
  EXPECT_DOUBLE_EQ(dx[2], 1.0);
  const Eigen::VectorXd z = evaluator.zero_crossings();
  EXPECT_DOUBLE_EQ(z[0], 3.0);   // v - rising
  EXPECT_DOUBLE_EQ(z[3], -1.0);  // v - falling
  evaluator.fire_zero_crossing(0, -1);  // v fell back below the rising limit
  EXPECT_EQ(evaluator.modes()[0], RateLimiter::kTracking);
  evaluator.fire_zero_crossing(5, -1);  // v fell below the falling limit
  EXPECT_EQ(evaluator.modes()[2], RateLimiter::kFalling);
}

TEST(RateLimiter, RefusesLimitsOfTheWrongSign) {
  EXPECT_THROW(RateLimiter(0.0, -1.0, 0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(RateLimiter(1.0, 1.0, 0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(RateLimiter(1.0, -1.0, 0.0, 0.0), std::invalid_argument);
  const std::string missing = load_error("rigflow: 1\nname: r\nblocks:\n  r: {type: rate_limiter}\n");
  EXPECT_NE(missing.find("'rising' is required"), std::string::npos) << missing;
  const std::string falling =
      load_error("rigflow: 1\nname: r\nblocks:\n  r: {type: rate_limiter, rising: 1, falling: 2}\n");
  EXPECT_NE(falling.find("test.yaml:4:"), std::string::npos) << falling;
  EXPECT_NE(falling.find("'falling' must be negative"), std::string::npos) << falling;
}

}  // namespace
}  // namespace rigflow::testing
