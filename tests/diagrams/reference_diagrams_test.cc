// The reference diagrams in diagrams/ against their closed-form solutions. The physical
// constants below restate each diagram's problem; the expected values are derived from them
// here, independently of the program. A second parameter set (given through --set style
// overrides) checks that the agreement is not a coincidence of one set of numbers.
#include <cmath>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

SimulationRun run_diagram(const std::string& name, const LoadOptions& options = {}) {
  return simulate_with_events(*compile_file(source_path("diagrams/" + name), options));
}

// ---------- harmonic oscillator: x'' = -omega^2 x ----------

void check_oscillator(const SimulationRun& run, double omega, double x0, double v0) {
  const auto x = run.table.series("position.out[0]");
  const auto v = run.table.series("velocity.out[0]");
  const double amplitude = std::hypot(x0, v0 / omega);
  const double energy0 = 0.5 * v0 * v0 + 0.5 * omega * omega * x0 * x0;
  ASSERT_GT(run.table.rows(), 500);
  double worst_x = 0, worst_v = 0, worst_energy = 0;
  for (int r = 0; r < run.table.rows(); ++r) {
    const double t = run.table.times()[r];
    const double exact_x = x0 * std::cos(omega * t) + v0 / omega * std::sin(omega * t);
    const double exact_v = -x0 * omega * std::sin(omega * t) + v0 * std::cos(omega * t);
    worst_x = std::max(worst_x, std::abs(x[r] - exact_x) / amplitude);
    worst_v = std::max(worst_v, std::abs(v[r] - exact_v) / (omega * amplitude));
    const double energy = 0.5 * v[r] * v[r] + 0.5 * omega * omega * x[r] * x[r];
    worst_energy = std::max(worst_energy, std::abs(energy - energy0) / energy0);
  }
  EXPECT_LT(worst_x, 1e-6);
  EXPECT_LT(worst_v, 1e-6);
  EXPECT_LT(worst_energy, 1e-6);
  std::printf("harmonic oscillator omega=%g: worst relative error x %.3g, v %.3g, energy %.3g\n", omega, worst_x,
              worst_v, worst_energy);
}

TEST(HarmonicOscillator, MatchesCosineAndSineAndKeepsItsEnergy) {
  check_oscillator(run_diagram("harmonic_oscillator.yaml"), 2 * M_PI, 1.0, 0.5);
}

TEST(HarmonicOscillator, OtherFrequencyAndInitialState) {
  LoadOptions options;
  options.overrides = {{"omega", "3"}, {"x0", "-0.2"}, {"v0", "2"}};
  check_oscillator(run_diagram("harmonic_oscillator.yaml", options), 3.0, -0.2, 2.0);
}

// ---------- saturated integrator: y' = A cos(omega t), held in [-L, L] ----------

struct SaturationSolution {
  double amplitude, omega, limit;
  double period() const { return 2 * M_PI / omega; }
  double swing() const { return amplitude / omega; }
  double reach_first() const { return std::asin(limit / swing()) / omega; }
  double leave_upper() const { return M_PI / (2 * omega); }
  // After leaving +L: y = L + swing (sin(omega t) - 1) reaches -L.
  double reach_lower() const { return (M_PI - std::asin(1 - 2 * limit / swing())) / omega; }

  std::vector<double> event_times(double t_end) const {
    std::vector<double> times = {reach_first()};
    for (double base = 0; base < t_end; base += period())
      for (double t : {leave_upper(), reach_lower(), leave_upper() + period() / 2, reach_lower() + period() / 2})
        if (base + t < t_end) times.push_back(base + t);
    return times;
  }

  double value(double t) const {
    if (t < reach_first()) return swing() * std::sin(omega * t);
    if (t < leave_upper()) return limit;
    const double s = leave_upper() + std::fmod(t - leave_upper(), period());  // one period after t2
    if (s < reach_lower()) return limit + swing() * (std::sin(omega * s) - 1);
    if (s < leave_upper() + period() / 2) return -limit;
    if (s < reach_lower() + period() / 2) return -limit + swing() * (std::sin(omega * s) + 1);
    return limit;
  }
};

void check_saturation(const SimulationRun& run, const SaturationSolution& exact, double t_end) {
  const std::vector<double> expected = exact.event_times(t_end);
  ASSERT_EQ(run.events.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(run.events[i], expected[i], 1e-8) << "event " << i;
  const auto y = run.table.series("y.out[0]");
  double worst = 0;
  for (int r = 0; r < run.table.rows(); ++r)
    worst = std::max(worst, std::abs(y[r] - exact.value(run.table.times()[r])) / exact.limit);
  EXPECT_LT(worst, 1e-6);
  double worst_event = 0;
  for (size_t i = 0; i < expected.size(); ++i) worst_event = std::max(worst_event, std::abs(run.events[i] - expected[i]));
  std::printf("saturated integrator: %zu limit events, worst time error %.3g s, worst relative error %.3g\n",
              expected.size(), worst_event, worst);
}

TEST(SaturatedIntegrator, ReachesAndLeavesTheLimitsAtTheAnalyticTimes) {
  check_saturation(run_diagram("saturated_integrator.yaml"), {1.0, M_PI, 0.25}, 4.0);
}

TEST(SaturatedIntegrator, OtherAmplitudeAndLimit) {
  LoadOptions options;
  options.overrides = {{"amplitude", "3"}, {"limit", "0.5"}};  // swing 3/pi = 0.955
  check_saturation(run_diagram("saturated_integrator.yaml", options), {3.0, M_PI, 0.5}, 4.0);
}

// ---------- bouncing ball: impacts from the geometric series ----------

struct BallSolution {
  double g, h, e, rest_speed;
  // Impact times until (and including) the one whose rebound is slower than rest_speed.
  std::vector<double> impacts() const {
    double t = std::sqrt(2 * h / g), speed = std::sqrt(2 * g * h);
    std::vector<double> times = {t};
    while (e * speed >= rest_speed) {
      t += 2 * e * speed / g;
      speed *= e;
      times.push_back(t);
    }
    return times;
  }
  double height(double t) const {
    const std::vector<double> times = impacts();
    if (t < times[0]) return h - 0.5 * g * t * t;
    double rebound = std::sqrt(2 * g * h);
    for (size_t k = 0; k + 1 < times.size(); ++k) {
      rebound *= e;
      if (t < times[k + 1]) return rebound * (t - times[k]) - 0.5 * g * (t - times[k]) * (t - times[k]);
    }
    return 0.0;  // at rest
  }
};

void check_ball(const SimulationRun& run, const BallSolution& exact) {
  const std::vector<double> expected = exact.impacts();
  ASSERT_EQ(run.events.size(), expected.size());
  double worst_time = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(run.events[i], expected[i], 1e-8) << "impact " << i;
    worst_time = std::max(worst_time, std::abs(run.events[i] - expected[i]));
  }
  // The closed-form limit of the series bounds the last impact.
  const double v1 = std::sqrt(2 * exact.g * exact.h);
  EXPECT_LT(expected.back(), std::sqrt(2 * exact.h / exact.g) + 2 * v1 * exact.e / (exact.g * (1 - exact.e)));
  const auto x = run.table.series("ball.x[0]");
  double worst = 0;
  for (int r = 0; r < run.table.rows(); ++r) {
    worst = std::max(worst, std::abs(x[r] - exact.height(run.table.times()[r])) / exact.h);
    EXPECT_GE(x[r], 0.0);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(x.back(), 0.0);
  EXPECT_EQ(run.table.series("ball.v[0]").back(), 0.0);
  std::printf("bouncing ball e=%g: %zu impacts, worst impact-time error %.3g s, worst height error %.3g\n",
              exact.e, expected.size(), worst_time, worst);
}

TEST(BouncingBall, BounceTimesFollowTheGeometricSeries) {
  check_ball(run_diagram("bouncing_ball.yaml"), {9.81, 1.0, 0.8, 1e-3});
}

TEST(BouncingBall, OtherHeightAndRestitution) {
  LoadOptions options;
  options.overrides = {{"h", "2.5"}, {"e", "0.5"}, {"g", "3.71"}};  // on Mars
  check_ball(run_diagram("bouncing_ball.yaml", options), {3.71, 2.5, 0.5, 1e-3});
}

}  // namespace
}  // namespace rigflow::testing
