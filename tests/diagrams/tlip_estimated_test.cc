// diagrams/tlip_estimated.yaml: paper 000's pendulum balanced from the encoder (theta2) and the
// biased, noisy rate gyro (theta1') through a Kalman filter with the gyro bias as a fifth state;
// diagrams/tlip_estimated_no_bias.yaml: the same without the bias state.
//
// Independent facts only: the estimation error is x_hat - x with x the true plant state logged
// in the same run; balance is judged against the equilibrium of equation (4)
// (tlip_reference.h); the bias estimate against the configured bias (0.005 rad/s, which walks
// by 1e-4 * sqrt(t) rad/s rms). docs/pendulum.md quotes the figures this test prints.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "tests/support/test_support.h"
#include "tests/support/tlip_reference.h"

namespace rigflow::testing {
namespace tlip_estimated {

// The diagram has hwio sensor blocks.
std::unique_ptr<CompiledDiagram> compile_with_sensors(const std::string& relative, const LoadOptions& options = {}) {
  return compile_file_with_hwio(source_path(relative), options);
}

constexpr double kBias = 0.005;  // rad/s, the diagram's gyro_bias

ResultTable run(const char* file, const TableTwoRow& row, int seed) {
  LoadOptions options;
  char initial[128];
  std::snprintf(initial, sizeof initial, "[%.4f, %.4f, %.4f, %.4f]", row.x[0], row.x[1], row.x[2], row.x[3]);
  options.overrides["plant.initial"] = initial;
  options.overrides["gyro.seed"] = std::to_string(seed);
  return simulate(*compile_with_sensors(file, options));
}

double column_at(const ResultTable& table, int r, const std::string& name) {
  return table.value(r, table.column(name));
}

// What one run shows: the worst |x - x_eq| per state over the run and over its last second,
// the sum of squared estimation errors per state, and the last bias estimate.
struct RunFigures {
  double worst[4] = {}, settled[4] = {}, squared_error[4] = {};
  int samples = 0;
  double last_bias = 0;
};

RunFigures figures(const ResultTable& table, bool has_bias_state) {
  const std::array<double, 4> equilibrium = tlip_equilibrium();
  const double t_end = table.times().back();
  RunFigures f;
  for (int r = 0; r < table.rows(); ++r) {
    for (int j = 0; j < 4; ++j) {
      const std::string index = "[" + std::to_string(j) + "]";
      const double x = column_at(table, r, "plant.x" + index);
      const double deviation = std::abs(x - equilibrium[j]);
      f.worst[j] = std::max(f.worst[j], deviation);
      if (table.times()[r] >= t_end - 1.0) f.settled[j] = std::max(f.settled[j], deviation);
      const double error = column_at(table, r, "filter.x_hat" + index) - x;
      f.squared_error[j] += error * error;
    }
    ++f.samples;
  }
  if (has_bias_state) f.last_bias = column_at(table, table.rows() - 1, "filter.x_hat[4]");
  return f;
}

// Bounds (rad, rad/s), about 1.5 times the worst of the 70 runs measured (docs/pendulum.md,
// printed below): the lower link stays within 0.12 rad of its equilibrium (it does not topple;
// the pendulum falls past about 0.3 rad), in the last second each state is within
// kSettledBound of it, and each run's RMS estimation error is below kRmsBound.
constexpr double kRmsBound[4] = {1.5e-3, 6e-3, 7e-4, 1.3e-3};
constexpr double kSettledBound[4] = {0.02, 0.15, 0.05, 0.3};
constexpr double kLeanBound = 0.12;

TEST(TlipEstimated, BalancesFromEveryTableTwoStateWithTenNoiseSeeds) {
  double rms_worst[4] = {}, rms_sum[4] = {}, worst[4] = {}, settled[4] = {}, bias_error = 0;
  int runs = 0;
  for (const TableTwoRow& row : kTableTwo) {
    for (int seed = 1; seed <= 10; ++seed) {
      const ResultTable table = run("diagrams/tlip_estimated.yaml", row, seed);
      ASSERT_GE(table.times().back(), 6.0 - 1e-9);
      ASSERT_NEAR(table.series("plant.x[0]")[0], row.x[0], 1e-12) << "the override took effect";
      const RunFigures f = figures(table, true);
      for (int j = 0; j < 4; ++j) {
        const double rms = std::sqrt(f.squared_error[j] / f.samples);
        EXPECT_LT(rms, kRmsBound[j]) << "state " << j << ", row " << row.x[0] << ", seed " << seed;
        rms_worst[j] = std::max(rms_worst[j], rms);
        rms_sum[j] += rms;
        worst[j] = std::max(worst[j], f.worst[j]);
        settled[j] = std::max(settled[j], f.settled[j]);
        EXPECT_LT(f.settled[j], kSettledBound[j]) << "state " << j << ", row " << row.x[0] << ", seed " << seed;
      }
      EXPECT_LT(f.worst[0], kLeanBound) << "row " << row.x[0] << ", seed " << seed;
      // The walk's rms after 6 s is 1e-4 * sqrt(6) = 2.4e-4 rad/s. The bound, about twice the
      // worst measured, is well below the bias: an estimate stuck at 0 fails.
      EXPECT_NEAR(f.last_bias, kBias, 1.5e-3) << "row " << row.x[0] << ", seed " << seed;
      bias_error = std::max(bias_error, std::abs(f.last_bias - kBias));
      ++runs;
    }
  }
  std::printf("tlip_estimated, %d runs: RMS estimation error (mean / worst run):\n", runs);
  const char* names[4] = {"theta1 (rad)", "theta1' (rad/s)", "theta2 (rad)", "theta2' (rad/s)"};
  for (int j = 0; j < 4; ++j)
    std::printf("  %-16s %.3e / %.3e; worst |x - x_eq| %.3e, in the last second %.3e\n", names[j],
                rms_sum[j] / runs, rms_worst[j], worst[j], settled[j]);
  std::printf("  bias estimate at 6 s: worst |b_hat - 0.005| = %.3e rad/s\n", bias_error);
}

// Without the bias state the filter reads the 0.005 rad/s bias as a rate of the lower link.
// Bound: in its last second the waist of a no-bias run is further from its trim than 6 times the
// bound the filter with the bias state keeps it within (kSettledBound[2] = 0.05 rad): 0.3 rad.
TEST(TlipEstimated, WithoutTheBiasStateTheGyroBiasDrivesThePendulumOff) {
  double smallest_waist_offset = 1e9;
  for (int seed = 1; seed <= 3; ++seed) {
    const ResultTable table = run("diagrams/tlip_estimated_no_bias.yaml", kTableTwo[0], seed);
    const RunFigures f = figures(table, false);
    std::printf("tlip_estimated_no_bias, seed %d: worst |x - x_eq| in the last second: theta1 %.3e rad, theta1' "
                "%.3e rad/s, theta2 %.3e rad, theta2' %.3e rad/s\n",
                seed, f.settled[0], f.settled[1], f.settled[2], f.settled[3]);
    smallest_waist_offset = std::min(smallest_waist_offset, f.settled[2]);
  }
  EXPECT_GT(smallest_waist_offset, 6 * kSettledBound[2]);
}

}  // namespace tlip_estimated
}  // namespace rigflow::testing
