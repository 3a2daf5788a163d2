// diagrams/bicycle_estimated.yaml: paper 002's R = 5 m, 6 m/s turn held by the LQ regulator
// fed from a Kalman filter on three sensors (lean-rate gyro with noise and bias, steering
// encoder, wheel speed) instead of the true state.
//
// Independent facts only: the posture is the optimal posture of paper 002's Fig. 2 (lean
// 0.5839 rad, steer 0.1772 rad at 6 m/s, R = 5 m; bicycle_turn_lq.yaml says where it comes
// from); the estimation error is x_hat - x with x the true state logged in the same run; the
// bias estimate is compared with the configured 0.005 rad/s. docs/bicycle.md quotes the figures
// this test prints.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "hwio/register.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace bicycle_estimated {

constexpr double kLeanTurn = 0.5839217482, kSteerTurn = 0.1772256135;  // rad
constexpr double kBias = 0.005;                                        // rad/s, the diagram's gyro_bias
constexpr double kConverged = 1.0;  // s: the error RMS is taken after the 5 degree start has been estimated

ResultTable run(int seed, const std::string& extra_key = "", const std::string& extra_value = "") {
  LoadOptions options;
  options.overrides["seed"] = std::to_string(seed);
  if (!extra_key.empty()) options.overrides[extra_key] = extra_value;
  return simulate(*compile_file_with_hwio(source_path("diagrams/bicycle_estimated.yaml"), options));
}

// What one run shows: the worst |lean - lean_turn| over the run; the mean lean and steer over its
// last second and their worst distance from that mean; the RMS estimation error per state after
// kConverged; the last bias estimate.
struct TurnFigures {
  double worst_lean = 0, settled_lean = 0, settled_steer = 0, rms[4] = {}, last_bias = 0, last_speed = 0;
};

TurnFigures turn_figures(const ResultTable& table) {
  const double t_end = table.times().back();
  TurnFigures f;
  int settled = 0, converged = 0;
  std::vector<int> truth(4), estimate(4);
  for (int j = 0; j < 4; ++j) {
    truth[j] = table.column("bike.state[" + std::to_string(j) + "]");
    estimate[j] = table.column("filter.x_hat[" + std::to_string(j) + "]");
  }
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r], lean = table.value(r, truth[0]);
    f.worst_lean = std::max(f.worst_lean, std::abs(lean - kLeanTurn));
    if (t >= t_end - 1.0) {
      f.settled_lean += lean;
      f.settled_steer += table.value(r, truth[1]);
      ++settled;
    }
    if (t < kConverged) continue;
    for (int j = 0; j < 4; ++j) {
      const double error = table.value(r, estimate[j]) - table.value(r, truth[j]);
      f.rms[j] += error * error;
    }
    ++converged;
  }
  f.settled_lean /= settled;
  f.settled_steer /= settled;
  for (double& rms : f.rms) rms = std::sqrt(rms / converged);
  f.last_bias = table.value(table.rows() - 1, table.column("filter.x_hat[4]"));
  f.last_speed = table.value(table.rows() - 1, table.column("bike.forward_speed[0]"));
  return f;
}

// Bounds, about twice the worst of the five runs measured (docs/bicycle.md, printed below). The
// posture: with its true state (bicycle_turn_lq.yaml) the regulator settles on it within 5e-6
// rad; from the sensors the bias estimate's error and the linear model leave about 1.3e-3 rad
// of lean. 3e-3 rad is a thirtieth of the 5 degree start. The RMS errors, rad and rad/s.
constexpr double kPostureBound = 3e-3;
constexpr double kRmsBound[4] = {2.5e-3, 4e-4, 2.5e-3, 3e-3};
constexpr int kSeeds = 5;

TEST(BicycleEstimated, HoldsTheTurnFromTheSensorsWithFiveNoiseSeeds) {
  TurnFigures worst;
  double bias_error = 0, lean_error = 0, steer_error = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const ResultTable table = run(seed);
    ASSERT_GE(table.times().back(), 5.0 - 1e-9) << "seed " << seed;
    const TurnFigures f = turn_figures(table);
    EXPECT_LT(f.worst_lean, 0.2) << "seed " << seed;  // it starts 0.087 rad off; it did not fall
    EXPECT_NEAR(f.settled_lean, kLeanTurn, kPostureBound) << "seed " << seed;
    EXPECT_NEAR(f.settled_steer, kSteerTurn, kPostureBound) << "seed " << seed;
    EXPECT_NEAR(f.last_speed, 6.0, 0.05) << "seed " << seed;
    for (int j = 0; j < 4; ++j) {
      EXPECT_LT(f.rms[j], kRmsBound[j]) << "state " << j << ", seed " << seed;
      worst.rms[j] = std::max(worst.rms[j], f.rms[j]);
    }
    // The bias walks by 1e-4 * sqrt(5) = 2.2e-4 rad/s rms in 5 s; the bound is well below the
    // bias itself, so an estimate stuck at 0 fails.
    EXPECT_NEAR(f.last_bias, kBias, 2e-3) << "seed " << seed;
    bias_error = std::max(bias_error, std::abs(f.last_bias - kBias));
    lean_error = std::max(lean_error, std::abs(f.settled_lean - kLeanTurn));
    steer_error = std::max(steer_error, std::abs(f.settled_steer - kSteerTurn));
    worst.worst_lean = std::max(worst.worst_lean, f.worst_lean);
  }
  std::printf("bicycle_estimated, %d seeds: worst |lean - lean_turn| %.3e rad; last-second mean lean and steer "
              "within %.3e and %.3e rad of the posture; bias estimate at 5 s within %.3e rad/s of 0.005\n",
              kSeeds, worst.worst_lean, lean_error, steer_error, bias_error);
  std::printf("  worst RMS estimation error after %.0f s: lean %.3e rad, steer %.3e rad, lean rate %.3e rad/s, "
              "steer rate %.3e rad/s\n",
              kConverged, worst.rms[0], worst.rms[1], worst.rms[2], worst.rms[3]);
}

// The mean of x_hat - x for the lean rate and the steer rate from 2 s to the end.
std::array<double, 2> mean_rate_errors(const ResultTable& table) {
  std::array<double, 2> sum{};
  int n = 0;
  for (int r = 0; r < table.rows(); ++r) {
    if (table.times()[r] < 2.0) continue;
    for (int j = 0; j < 2; ++j)
      sum[j] += table.value(r, table.column("filter.x_hat[" + std::to_string(j + 2) + "]")) -
                table.value(r, table.column("bike.state[" + std::to_string(j + 2) + "]"));
    ++n;
  }
  return {sum[0] / n, sum[1] / n};
}

// Without the bias state (the diagram with `bias_on` and Qn's bias row taken out) the filter
// reads part of the 0.005 rad/s bias as lean rate, and its model then needs a steer rate too:
// both rate estimates are off on average by more than a fifth of the bias. With the bias state
// neither mean error reaches a tenth of it. (The posture is held either way: the regulator's
// lean-rate gain is small; docs/bicycle.md.)
TEST(BicycleEstimated, TheBiasStateTakesTheGyroBiasOutOfTheRateEstimates) {
  std::string text = file_text(source_path("diagrams/bicycle_estimated.yaml"));
  const auto cut = [&text](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  cut("    bias_on: [1]\n", "");
  cut("Qn: [1e-14, 1e-14, 1e-12, 1e-8, 1e-9]", "Qn: [1e-14, 1e-14, 1e-12, 1e-8]");
  cut("{filter.x_hat: [rad, rad, rad/s, rad/s, rad/s]}", "{filter.x_hat: [rad, rad, rad/s, rad/s]}");
  const CompiledDiagram without(build_diagram(load_diagram_text(text, "bicycle_estimated_no_bias.yaml"),
                                              hwio::standard_and_hwio_registry()));
  const std::array<double, 2> biased = mean_rate_errors(simulate(without));
  const std::array<double, 2> corrected = mean_rate_errors(run(1));
  std::printf("mean rate errors from 2 s, seed 1: without the bias state lean rate %.2e, steer rate %.2e rad/s; "
              "with it %.2e, %.2e rad/s\n", biased[0], biased[1], corrected[0], corrected[1]);
  for (int j = 0; j < 2; ++j) {
    EXPECT_GT(std::abs(biased[j]), kBias / 5) << "rate " << j;
    EXPECT_LT(std::abs(corrected[j]), kBias / 10) << "rate " << j;
  }
}

}  // namespace bicycle_estimated
}  // namespace rigflow::testing
