// Step metrics (framework/control/step_metrics.h) of sampled closed-form responses: the
// underdamped second-order step (overshoot exp(-pi zeta / sqrt(1 - zeta^2)), peak time pi / wd;
// rise and settling times solved on the closed form by bisection here), and a non-minimum-phase
// step with a known undershoot.
#include "framework/control/step_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

namespace rigflow::control {
namespace step_metrics_test {

using std::numbers::pi;

// y(t) = 1 - exp(-zeta wn t) (cos wd t + zeta / sqrt(1 - zeta^2) sin wd t), wd = wn sqrt(1 - zeta^2).
double second_order(double t, double zeta, double wn) {
  const double root = std::sqrt(1 - zeta * zeta), wd = wn * root;
  return 1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / root * std::sin(wd * t));
}

// The t in [a, b] where f changes sign, by bisection.
double solve(const std::function<double(double)>& f, double a, double b) {
  const bool at_a = f(a) < 0;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((f(m) < 0) == at_a ? a : b) = m;
  }
  return 0.5 * (a + b);
}

struct Sampled {
  std::vector<double> t, y;
};
Sampled sample(const std::function<double(double)>& y, double t0, double t1, double dt) {
  Sampled s;
  for (int k = 0; t0 + k * dt <= t1 + 1e-12; ++k) s.t.push_back(t0 + k * dt), s.y.push_back(y(t0 + k * dt));
  return s;
}

TEST(StepMetrics, UnderdampedSecondOrderMatchesItsClosedForm) {
  const double zeta = 0.3, wn = 2, wd = wn * std::sqrt(1 - zeta * zeta), step = 0.5;
  const auto y = [&](double t) { return t < step ? 0.0 : second_order(t - step, zeta, wn); };
  const Sampled s = sample(y, 0, 30.5, 1e-3);
  const StepMetrics m = step_metrics(s.t, s.y, step);
  const double tp = pi / wd;
  EXPECT_NEAR(m.overshoot, 100 * std::exp(-pi * zeta / std::sqrt(1 - zeta * zeta)), 1e-4);
  EXPECT_NEAR(m.peak_time, tp, 1e-5);
  EXPECT_NEAR(m.peak, 1 + std::exp(-pi * zeta / std::sqrt(1 - zeta * zeta)), 1e-7);
  const auto yy = [&](double t) { return second_order(t, zeta, wn); };
  const double t10 = solve([&](double t) { return yy(t) - 0.1; }, 0, tp);
  const double t90 = solve([&](double t) { return yy(t) - 0.9; }, 0, tp);
  EXPECT_NEAR(m.rise_time, t90 - t10, 1e-6);
  // Settling: the last time |y - 1| = 0.02; the envelope exp(-zeta wn t) sqrt(1 + zeta^2/(1-zeta^2))
  // is below 0.02 after 4.2/(zeta wn) = 7 s, so scan back from 10 s for the last excursion.
  double last = 10;
  while (std::abs(yy(last) - 1) <= 0.02) last -= 1e-4;
  const double ts = solve([&](double t) { return std::abs(yy(t) - 1) - 0.02; }, last, last + 1e-4);
  EXPECT_NEAR(m.settling_time, ts, 1e-5);
  EXPECT_NEAR(m.undershoot, 0, 1e-12);
  EXPECT_FALSE(m.steady_state_error.has_value());
  // A band of 5 %: the same way.
  StepMetricsOptions wide;
  wide.settling_band = 0.05;
  last = 10;
  while (std::abs(yy(last) - 1) <= 0.05) last -= 1e-4;
  const double ts5 = solve([&](double t) { return std::abs(yy(t) - 1) - 0.05; }, last, last + 1e-4);
  EXPECT_NEAR(step_metrics(s.t, s.y, step, {}, wide).settling_time, ts5, 1e-5);
}

// A step down from 5 to 2 along the same shape: the overshoot (below 2) in percent of the step.
TEST(StepMetrics, AStepDownIsMeasuredInItsOwnDirection) {
  const double zeta = 0.5, wn = 3;
  const Sampled s = sample([&](double t) { return 5 - 3 * second_order(t, zeta, wn); }, 0, 20, 1e-3);
  std::vector<double> reference(s.t.size(), 2.0);
  const StepMetrics m = step_metrics(s.t, s.y, 0.0, reference);
  const double os = std::exp(-pi * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(m.overshoot, 100 * os, 1e-4);
  EXPECT_NEAR(m.peak, 2 - 3 * os, 1e-6);
  ASSERT_TRUE(m.steady_state_error.has_value());
  EXPECT_NEAR(*m.steady_state_error, 2 - s.y.back(), 1e-15);
}

// (1 - s) / (s + 1)^2: y = 1 - exp(-t) - 2 t exp(-t), lowest at t = 0.5, y = 1 - 2 exp(-0.5):
// an undershoot of 100 (2 exp(-0.5) - 1) %, no overshoot.
TEST(StepMetrics, NonMinimumPhaseStepHasItsUndershoot) {
  const Sampled s = sample([](double t) { return 1 - std::exp(-t) - 2 * t * std::exp(-t); }, 0, 40, 1e-3);
  const StepMetrics m = step_metrics(s.t, s.y, 0.0);
  EXPECT_NEAR(m.undershoot, 100 * (2 * std::exp(-0.5) - 1), 1e-5);
  EXPECT_NEAR(m.overshoot, 0, 1e-9);
}

TEST(StepMetrics, RefusesASignalWithoutAStep) {
  const std::vector<double> t = {0, 1, 2, 3}, flat = {1, 1, 1, 1};
  EXPECT_THROW(step_metrics(t, flat, 0.0), std::invalid_argument);
  EXPECT_THROW(step_metrics(t, {1, 2}, 0.0), std::invalid_argument);
  EXPECT_THROW(step_metrics(t, {0, 1, 2, 3}, 2.5), std::invalid_argument);  // one sample after the step
  EXPECT_EQ(first_change_time(t, {0, 0, 1, 1}), 2.0);
  EXPECT_FALSE(first_change_time(t, flat).has_value());
}

}  // namespace step_metrics_test
}  // namespace rigflow::control
