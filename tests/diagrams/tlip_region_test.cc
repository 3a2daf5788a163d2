// diagrams/sweeps/tlip_region.yaml (issue 7): the region of attraction of the Fig. 4 loop next to
// equation (19) of paper 000. The real sweep file is run on the real grid; the only change is a
// copy of its diagram whose solver gives up after 2000 steps between outputs (a balancing run needs
// far fewer; a diverging one otherwise spends 500000 steps before CVODE fails), which takes the
// sweep from minutes to seconds without changing which states balance (checked once: all 441 agree).
// A second sweep runs the LINEARISED loop (a state_space plant of the exact linearisation, the
// same saturating gyro and LQR), where eq. (19) with that loop's own coefficients and the gyro's
// range as threshold is a theorem: the gyro never clips, so every state inside must balance.
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include "blocks/control/lqr.h"
#include "framework/control/peak_response.h"
#include "framework/sweep/sweep_runner.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {


std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not found";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

struct Row {
  double d_theta1 = 0, d_rate1 = 0, peak_rate = 0;
  bool balanced = false, inside = false;
};

// The rows of a results file (columns run,d_theta1,d_rate1,status,balanced,peak_rate,inside_eq19,...).
std::vector<Row> read_rows(const std::string& path) {
  std::istringstream file(file_text(path));
  std::vector<Row> rows;
  bool header = true;
  for (std::string line; std::getline(file, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      EXPECT_EQ(line.rfind("run,d_theta1,d_rate1,status,balanced,peak_rate,inside_eq19,", 0), 0u) << line;
      header = false;
      continue;
    }
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; cells.size() < 7 && std::getline(fields, cell, ',');) cells.push_back(cell);
    Row row;
    row.d_theta1 = std::stod(cells[1]);
    row.d_rate1 = std::stod(cells[2]);
    row.balanced = cells[4] == "1";
    row.peak_rate = cells[5].empty() ? INFINITY : std::stod(cells[5]);
    row.inside = cells[6] == "1";
    rows.push_back(row);
  }
  return rows;
}

struct Workspace {
  std::string dir = (std::filesystem::temp_directory_path() / ("rigflow_region_" + std::to_string(::getpid()))).string();
  Workspace() { std::filesystem::create_directories(dir); }
  ~Workspace() { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  }
};

std::vector<Row> run(const std::string& sweep_file) {
  const auto spec = sweep::load_sweep_file(sweep_file);
  sweep::SweepOptions options;
  options.threads = 2;
  options.out = sweep_file + ".csv";
  const auto summary = sweep::run_sweep(spec, standard_registry(), options);
  EXPECT_EQ(summary.finished, summary.total);
  return read_rows(options.out);
}

const std::string kDiagram = "diagrams/tlip_momentum.yaml";
const std::string kSolver = "solver: {method: bdf, rtol: 1e-9, atol: 1e-11}";
const std::string kFastSolver = "solver: {method: bdf, rtol: 1e-9, atol: 1e-11, max_steps: 2000}";

// The gyro's range from the diagram's parameter (rad/s).
double gyro_range() {
  std::smatch m;
  const std::string text = file_text(source_path(kDiagram));
  EXPECT_TRUE(std::regex_search(text, m, std::regex(R"(gyro_range: ([0-9.]+) deg/s)")));
  return std::stod(m[1]) * M_PI / 180;
}

TEST(TlipRegion, NonlinearLoopNextToEquationNineteen) {
  Workspace work;
  const std::string region = file_text(source_path("diagrams/sweeps/tlip_region.yaml"));
  // Equation (19) as the sweep file states it: c1 |d_theta1| + c2 |d_rate1| < threshold.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(region, m, std::regex(R"re(value: "([0-9.]+)\*abs\(d_theta1\) \+ ([0-9.]+)\*abs\(d_rate1\) < ([0-9.]+)")re")));
  const double c1 = std::stod(m[1]), c2 = std::stod(m[2]), threshold = std::stod(m[3]);
  work.write("tlip_fast.yaml", replaced(file_text(source_path(kDiagram)), kSolver, kFastSolver));
  const auto rows = run(work.write("region.yaml", replaced(region, "diagram: ../tlip_momentum.yaml", "diagram: tlip_fast.yaml")));
  ASSERT_EQ(rows.size(), 441u);
  const double range = gyro_range();
  int balanced = 0, inside = 0, inside_failed = 0, outside_balanced = 0;
  double lowest_failure = INFINITY;
  for (const Row& r : rows) {
    const double ratio = (c1 * std::abs(r.d_theta1) + c2 * std::abs(r.d_rate1)) / threshold;
    EXPECT_EQ(r.inside, ratio < 1) << r.d_theta1 << ", " << r.d_rate1;
    balanced += r.balanced;
    inside += r.inside;
    outside_balanced += r.balanced && !r.inside;
    // (a) sufficient with a 10 % margin.
    if (ratio < 0.9) {
      EXPECT_TRUE(r.balanced) << "state " << r.d_theta1 << ", " << r.d_rate1 << " at " << ratio;
    }
    if (r.inside && !r.balanced) {
      ++inside_failed;
      lowest_failure = std::min(lowest_failure, ratio);
      // (d) the failures inside are the gyro's clipping, near the edge.
      EXPECT_GE(ratio, 0.9);
      EXPECT_GT(r.peak_rate, range) << "fails without clipping: " << r.d_theta1 << ", " << r.d_rate1;
    }
  }
  // (c) conservative: many balancing states lie outside (19).
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside_balanced, 0);
  std::printf("nonlinear loop: %d of %zu balance; %d inside (19), %d of them fail (lowest at %.3f of the bound); "
              "%d of %d balancing states (%.0f %%) outside (19)\n",
              balanced, rows.size(), inside, inside_failed, lowest_failure, outside_balanced, balanced,
              100.0 * outside_balanced / std::max(balanced, 1));
}

// c_j = max_t |[exp(Acl t)]_(1, j)| by an eigen-decomposition on a 1 ms grid over 20 s: a second
// method beside control::peak_coefficients (which `rigflow analyze` prints).
Eigen::VectorXd peaks_by_eigenvectors(const Eigen::MatrixXd& Acl) {
  Eigen::EigenSolver<Eigen::MatrixXd> eigen(Acl);
  const Eigen::MatrixXcd V = eigen.eigenvectors(), Vinv = V.inverse();
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(Acl.cols());
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * 1e-3;
    const Eigen::VectorXcd growth = (eigen.eigenvalues() * t).array().exp();
    const Eigen::RowVectorXcd row = V.row(1) * growth.asDiagonal() * Vinv;
    for (int j = 0; j < Acl.cols(); ++j) peak[j] = std::max(peak[j], std::abs(row[j].real()));
  }
  return peak;
}

TEST(TlipRegion, EquationNineteenIsSufficientForTheLinearisedLoop) {
  Workspace work;
  auto compiled = compile_file(source_path(kDiagram));
  const Diagram& d = compiled->diagram();
  const StateFeedbackDesign& lqr = state_feedback(d, "controller");
  const Eigen::MatrixXd A = lqr.A, B = lqr.B, K = lqr.K;
  const Eigen::VectorXd c = control::peak_coefficients(A - B * K, 1).coefficients;
  const Eigen::VectorXd second = peaks_by_eigenvectors(A - B * K);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(c[j], second[j], 1e-3 * c[j]) << "coefficient " << j;
  auto matrix = [](const Eigen::MatrixXd& M) {
    std::string s = "[";
    for (int i = 0; i < M.rows(); ++i) {
      s += i ? ", [" : "[";
      for (int j = 0; j < M.cols(); ++j) s += (j ? ", " : "") + number(M(i, j));
      s += "]";
    }
    return s + "]";
  };
  const double range = gyro_range();
  // Deviations from the equilibrium; the gyro clips theta1' itself (its equilibrium value is 0).
  work.write("linear.yaml", "rigflow: 1\nname: tlip_linearised\nblocks:\n"
                            "  plant: {type: state_space, A: " + matrix(A) + ", B: " + matrix(B) +
                            ", C: " + matrix(Eigen::MatrixXd::Identity(4, 4)) + "}\n"
                            "  gyro: {type: saturation, lower: " + number(-range) + ", upper: " + number(range) + "}\n"
                            "  measured: {type: mux, inputs: 4}\n"
                            "  controller: {type: lqr, A: " + matrix(A) + ", B: " + matrix(B) +
                            ", Q: [10, 0.1, 10, 0.1], R: 1}\n"
                            "wires:\n  - plant.out[0] -> measured.in0\n  - plant.out[1] -> gyro.in\n"
                            "  - gyro.out -> measured.in1\n  - plant.out[2] -> measured.in2\n"
                            "  - plant.out[3] -> measured.in3\n  - measured.out -> controller.x\n"
                            "  - controller.u -> plant.in\n"
                            "simulation: {t_end: 10 s, dt_out: 0.01 s, " + kFastSolver + "}\n");
  {
    auto linear = compile_file(work.dir + "/linear.yaml");
    const Diagram& l = linear->diagram();
    const Eigen::MatrixXd K_linear = state_feedback(l, "controller").K;
    EXPECT_LT((K_linear - K).norm(), 1e-6 * K.norm()) << "not the same LQR";
  }
  // The same grid as the nonlinear sweep.
  const auto region = sweep::load_sweep_file(source_path("diagrams/sweeps/tlip_region.yaml"));
  auto grid = [](const sweep::Variable& v) {
    return "{grid: {from: " + number(v.values.front()) + ", to: " + number(v.values.back()) +
           ", count: " + std::to_string(v.values.size()) + "}}";
  };
  const std::string eq19 = number(c[0]) + "*abs(d_theta1) + " + number(c[1]) + "*abs(d_rate1)";
  const auto rows = run(work.write("region.yaml", "rigflow_sweep: 1\ndiagram: linear.yaml\nvariables:\n"
                                                  "  d_theta1: " + grid(region.variables[0]) + "\n"
                                                  "  d_rate1: " + grid(region.variables[1]) + "\n"
                                                  "set:\n  plant.x0: [d_theta1, d_rate1, 0, 0]\nmetrics:\n"
                                                  "  balanced: {settled: plant.out, target: 0, band: 1e-3, by: 8}\n"
                                                  "  peak_rate: {max_abs: \"plant.out[1]\"}\n"
                                                  "  inside_eq19: {value: \"" + eq19 + " < " + number(range) + "\"}\n"));
  ASSERT_EQ(rows.size(), 441u);
  int balanced = 0, inside = 0, outside_balanced = 0;
  double edge = 0;
  for (const Row& r : rows) {
    const double bound = c[0] * std::abs(r.d_theta1) + c[1] * std::abs(r.d_rate1);
    balanced += r.balanced;
    outside_balanced += r.balanced && !r.inside;
    if (!r.inside) continue;
    ++inside;
    edge = std::max(edge, bound / range);
    // (b) strictly sufficient, and the bound holds: |theta1'(t)| <= sum c_j |x_j(0)|.
    EXPECT_TRUE(r.balanced) << "state " << r.d_theta1 << ", " << r.d_rate1 << " inside (19) fails";
    EXPECT_LE(r.peak_rate, bound * (1 + 1e-6)) << r.d_theta1 << ", " << r.d_rate1;
  }
  EXPECT_GT(edge, 0.95) << "no state near the edge of (19): the grid does not probe it";
  EXPECT_GT(outside_balanced, 0);
  std::printf("linearised loop: coefficients %.4f %.4f %.4f %.4f, threshold %.4f rad/s; %d of %zu balance; "
              "%d inside (19), all balance (closest at %.3f of the bound); %d of %d balancing states "
              "(%.0f %%) outside (19)\n",
              c[0], c[1], c[2], c[3], range, balanced, rows.size(), inside, edge, outside_balanced, balanced,
              100.0 * outside_balanced / std::max(balanced, 1));
}

}  // namespace
}  // namespace rigflow::testing
