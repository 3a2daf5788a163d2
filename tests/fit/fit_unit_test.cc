// The fit library against known truths: data simulated offline with known parameters and seeded
// noise, fitted from other start values. A gain (linear in its parameter: the estimate and its
// standard error have closed forms) and a first-order low-pass (truth inside the 95 % interval,
// the reported standard error against the spread of the estimates over seeds).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <unistd.h>

#include "blocks/standard_blocks.h"
#include "framework/csv_writer.h"
#include "framework/fit/fit.h"
#include "framework/loader.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace fit_unit_test {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("fit-unit-" + std::to_string(::getpid()) + "-" + name)).string();
}

void simulate_to_csv(const std::string& yaml, const std::string& path) {
  auto compiled = compile_text(yaml);
  Simulator simulator(*compiled, compiled->diagram().simulation);
  CsvWriter writer(path);
  simulator.run(writer);
}

int column(const fit::FitData& data, const std::string& name) {
  const int c = data.column(name);
  return c >= 0 ? c : data.column(name + "[0]");
}

// y = k u + noise, u a held sine; the model is the gain alone.
std::string gain_diagram(double k, int seed) {
  return "rigflow: 1\nblocks:\n"
         "  wave: {type: sine, amplitude: 1.5, frequency: 0.7}\n"
         "  u: {type: zero_order_hold, period: 0.01}\n"
         "  plant: {type: gain, k: " + std::to_string(k) + "}\n"
         "  noise: {type: noise, power: [1e-4], period: 0.01, seed: " + std::to_string(seed) + "}\n"
         "  meas: {type: sum}\n"
         "wires: [wave.out -> u.in, u.out -> plant.in, plant.out -> meas.in0, noise.out -> meas.in1]\n"
         "log: [u.out, meas.out]\n"
         "simulation: {t_end: 3, dt_out: 0.01, solver: {method: rk4, step: 0.01}}\n";
}

// A first-order low-pass of cutoff `fc` Hz driven by a held square-ish wave, its output noisy.
std::string lag_diagram(double fc, int seed) {
  return "rigflow: 1\nblocks:\n"
         "  wave: {type: sine, amplitude: 1.0, frequency: 0.9}\n"
         "  u: {type: zero_order_hold, period: 0.01}\n"
         "  plant: {type: low_pass, order: 1, cutoff: " + std::to_string(fc) + "}\n"
         "  noise: {type: noise, power: [1e-6], period: 0.01, seed: " + std::to_string(seed) + "}\n"
         "  meas: {type: sum}\n"
         "  sample: {type: zero_order_hold, period: 0.01}\n"
         "wires: [wave.out -> u.in, u.out -> plant.in, plant.out -> meas.in0, noise.out -> meas.in1, meas.out -> sample.in]\n"
         "log: [u.out, sample.out]\n"
         "simulation: {t_end: 4, dt_out: 0.01, solver: {method: bdf, rtol: 1e-10, atol: 1e-12}}\n";
}

// The plant's input driven by u.out, held over each row; its output compared with `out_column`.
fit::Experiment held_experiment(const fit::FitData& data, const fit::ModelBlock& model, const std::string& out_column) {
  fit::Experiment x;
  x.data = &data;
  x.hold = true;
  x.inputs = {{model.inputs("plant.in")[0], column(data, "u.out")}};
  x.outputs = {{model.outputs("plant.out")[0], column(data, out_column), -1}};
  return x;
}

struct Fitted {
  fit::FitOutcome outcome;
  std::vector<double> u, y;
};

Fitted fit_one(const std::string& yaml, const std::string& key, double start, const std::string& out_column) {
  const std::string path = temp("data.csv");
  simulate_to_csv(yaml, path);
  const fit::FitData data = fit::read_fit_data(path);
  const fit::ModelBlock model(load_diagram_text(yaml, "unit.yaml"), "plant", standard_registry());
  const fit::Experiment x = held_experiment(data, model, out_column);
  std::vector<fit::FitParameter> params = {model.parameter(key)};
  params[0].start = start;
  fit::FitSettings settings;
  settings.max_step = 0.0025;
  fit::FitProblem problem(model, params, {x}, settings);
  Fitted f;
  f.outcome = fit::run_fit(problem, {});
  f.u = data.columns[x.inputs[0].column];
  f.y = data.columns[x.outputs[0].column];
  std::filesystem::remove(path);
  return f;
}

TEST(FitUnit, GainEstimateAndStandardErrorMatchTheClosedForms) {
  for (const int seed : {1, 2, 3}) {
    const Fitted f = fit_one(gain_diagram(2.5, seed), "plant.k", 1.0, "meas.out");
    ASSERT_TRUE(f.outcome.solve.converged) << f.outcome.solve.reason;
    // Linear least squares: k = sum(u y) / sum(u^2), se = sqrt(SSR / (m - 1) / sum(u^2)).
    double uy = 0, uu = 0;
    for (std::size_t i = 0; i < f.u.size(); ++i) {
      uy += f.u[i] * f.y[i];
      uu += f.u[i] * f.u[i];
    }
    const double k = uy / uu;
    double ssr = 0;
    for (std::size_t i = 0; i < f.u.size(); ++i) ssr += std::pow(f.y[i] - k * f.u[i], 2);
    const double se = std::sqrt(ssr / (f.u.size() - 1) / uu);
    const auto& s = f.outcome.statistics;
    EXPECT_NEAR(s.values[0], k, 1e-9 * k) << "seed " << seed;
    EXPECT_NEAR(s.standard_errors[0], se, 1e-4 * se) << "seed " << seed;
    EXPECT_LT(s.lower95[0], 2.5) << "seed " << seed;
    EXPECT_GT(s.upper95[0], 2.5) << "seed " << seed;
  }
}

TEST(FitUnit, LowPassCutoffInsideItsIntervalAndItsErrorMatchesTheSpreadOverSeeds) {
  const double truth = 2.0;
  std::vector<double> estimates, errors;
  for (int seed = 1; seed <= 12; ++seed) {
    const Fitted f = fit_one(lag_diagram(truth, seed), "plant.cutoff", 1.4, "sample.out");
    ASSERT_TRUE(f.outcome.solve.converged) << f.outcome.solve.reason;
    const auto& s = f.outcome.statistics;
    if (seed <= 3) {
      EXPECT_LT(s.lower95[0], truth) << "seed " << seed;
      EXPECT_GT(s.upper95[0], truth) << "seed " << seed;
    }
    estimates.push_back(s.values[0]);
    errors.push_back(s.standard_errors[0]);
  }
  double mean = 0, mean_error = 0;
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    mean += estimates[i] / estimates.size();
    mean_error += errors[i] / errors.size();
  }
  double spread = 0;
  for (const double e : estimates) spread += (e - mean) * (e - mean) / (estimates.size() - 1);
  spread = std::sqrt(spread);
  std::cout << "low-pass cutoff over 12 seeds: mean " << mean << " Hz, spread " << spread
            << " Hz, mean reported standard error " << mean_error << " Hz\n";
  // 12 samples: the sample deviation is within a factor 0.6..1.5 of the true one at ~98 %.
  EXPECT_GT(mean_error, 0.6 * spread);
  EXPECT_LT(mean_error, 1.6 * spread);
  EXPECT_NEAR(mean, truth, 3 * spread / std::sqrt(12.0));
}

}  // namespace fit_unit_test
}  // namespace rigflow::testing

namespace rigflow::testing {
namespace fit_unit_test {

// A gain's output is linear in k: the exact sensitivity d y / d k is the input itself.
TEST(FitUnit, TheFiniteDifferenceSensitivityOfAGainIsItsInput) {
  const std::string yaml = gain_diagram(2.5, 1), path = temp("gain.csv");
  simulate_to_csv(yaml, path);
  const fit::FitData data = fit::read_fit_data(path);
  const fit::ModelBlock model(load_diagram_text(yaml, "unit.yaml"), "plant", standard_registry());
  fit::Experiment x;
  x.data = &data;
  x.inputs = {{model.inputs("plant.in")[0], column(data, "u.out")}};
  x.outputs = {{model.outputs("plant.out")[0], column(data, "meas.out"), -1}};
  const fit::FitProblem problem(model, {model.parameter("plant.k")}, {x}, {});
  Eigen::MatrixXd J;
  problem.jacobian(problem.start(), J);
  const auto& u = data.columns[x.inputs[0].column];
  double worst = 0, largest = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    // J is d r / d z with k = scale * z: d y / d k * scale.
    worst = std::max(worst, std::abs(J(static_cast<int>(i), 0) / problem.scale(0) - u[i]));
    largest = std::max(largest, std::abs(u[i]));
  }
  EXPECT_LT(worst, 1e-9 * largest);
  std::filesystem::remove(path);
}

}  // namespace fit_unit_test
}  // namespace rigflow::testing

namespace rigflow::testing {
namespace fit_unit_test {

// --delay: the first rows' outputs answer inputs logged before the log began, so they cannot be
// fitted. Here y[i] = k u[i - 2], and the two rows before the log had inputs (-3) unlike the first
// logged one: a fit that drove those rows with the first logged input would be biased. The data
// is exact, so the estimate must be k itself.
TEST(FitUnit, TheRowsBeforeADelayedInputIsKnownAreNotFitted) {
  const double k = 2.5, dt = 0.01;
  const std::string path = temp("delayed-gain.csv");
  {
    std::ofstream file(path);
    file.precision(17);
    file << "t,u.out,meas.out\n";
    const auto u = [](int i) { return i < 0 ? -3.0 : 1.0 + std::sin(0.3 * i); };
    for (int i = 0; i < 200; ++i) file << i * dt << "," << u(i) << "," << k * u(i - 2) << "\n";
  }
  const std::string yaml = gain_diagram(1.0, 1);
  const fit::FitData data = fit::read_fit_data(path);
  const fit::ModelBlock model(load_diagram_text(yaml, "unit.yaml"), "plant", standard_registry());
  const fit::Experiment x = held_experiment(data, model, "meas.out");
  fit::FitSettings settings;
  settings.delay = 2 * dt;
  fit::FitProblem problem(model, {model.parameter("plant.k")}, {x}, settings);
  EXPECT_EQ(problem.num_residuals(), 198);
  const fit::FitOutcome outcome = fit::run_fit(problem, {});
  ASSERT_TRUE(outcome.solve.converged) << outcome.solve.reason;
  EXPECT_NEAR(outcome.statistics.values[0], k, 1e-9 * k);
  std::filesystem::remove(path);
}

}  // namespace fit_unit_test
}  // namespace rigflow::testing
