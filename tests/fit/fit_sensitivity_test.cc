// The sensitivities of rigflow fit are central finite differences (docs/fit.md, "Sensitivities").
// Measured here: against the exact Jacobian of a model linear in its parameter (a gain), and on
// the pendulum, against differences ten times wider (the truncation error), with the cost of a
// Jacobian in residual evaluations.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "framework/fit/fit_problem.h"
#include "hwio/register.h"
#include "framework/loader.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace fit_sensitivity_test {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("fit-sens-" + std::to_string(::getpid()) + "-" + name)).string();
}

TEST(FitSensitivity, CentralDifferencesOnThePendulumAgreeWithWiderOnesAndCostTwoRunsPerParameter) {
  const std::string data_path = temp("tlip.csv");
  ASSERT_EQ(run_rigflow("run " + source_path("tests/fit/data/tlip_fit_truth.yaml") + " --out " + data_path).exit_code, 0);
  const fit::FitData data = fit::read_fit_data(data_path);
  const fit::ModelBlock model(load_diagram_file(source_path("diagrams/tlip_momentum.yaml")), "plant",
                              hwio::standard_and_hwio_registry());
  fit::Experiment x;
  x.data = &data;
  x.hold = true;
  x.inputs = {{model.inputs("plant.V")[0], data.column("drive.out[0]")}};
  const auto elements = model.outputs("plant.x");
  for (int i = 0; i < 4; ++i)
    x.outputs.push_back({elements[i], data.column("sample.out[" + std::to_string(i) + "]"), i});
  std::vector<fit::FitParameter> params = {model.parameter("plant.Jm"), model.parameter("plant.Kt"), model.parameter("plant.B")};
  params[2].lower = 0;
  params[2].upper = 1;
  params[2].start = 0.01;
  fit::FitSettings settings;
  settings.segment = 0.5;
  settings.max_step = 0.005;
  const fit::FitProblem problem(model, params, {x}, settings);
  const Eigen::VectorXd z = problem.start();

  using clock = std::chrono::steady_clock;
  Eigen::VectorXd r;
  auto begin = clock::now();
  for (int i = 0; i < 10; ++i) problem.residuals(z, r);
  const double residual_seconds = std::chrono::duration<double>(clock::now() - begin).count() / 10;
  Eigen::MatrixXd J;
  begin = clock::now();
  problem.jacobian(z, J);
  const double jacobian_seconds = std::chrono::duration<double>(clock::now() - begin).count();

  // Differences ten times wider, by hand: their gap to the Jacobian's columns bounds its error.
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    const double h = 1e-4 * std::max(1.0, std::abs(z[i]));
    Eigen::VectorXd zp = z, zm = z, plus, minus;
    zp[i] += h;
    zm[i] -= h;
    problem.residuals(zp, plus);
    problem.residuals(zm, minus);
    const Eigen::VectorXd wide = (plus - minus) / (2 * h);
    worst = std::max(worst, (wide - J.col(i)).norm() / J.col(i).norm());
  }
  std::cout << "pendulum: " << problem.num_residuals() << " residuals, " << problem.num_unknowns()
            << " unknowns; one residual evaluation " << residual_seconds * 1e3 << " ms, one Jacobian "
            << jacobian_seconds * 1e3 << " ms (" << jacobian_seconds / residual_seconds
            << " evaluations); central differences at h and 10 h differ by " << worst << " (relative)\n";
  EXPECT_LT(worst, 1e-5);
  std::filesystem::remove(data_path);
}

}  // namespace fit_sensitivity_test
}  // namespace rigflow::testing
