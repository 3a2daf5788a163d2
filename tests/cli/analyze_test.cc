// rigflow analyze on the paper's printed matrices (diagrams/tlip_printed_matrices.yaml):
// alpha_min, the amplitude bounds and the switching coefficients against papers.md / the issue.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/support/json_numbers.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

TEST(Analyze, PrintedMatricesGiveThePapersMarginsAndCoefficients) {
  const CommandResult result =
      run_rigflow("analyze --json " + source_path("diagrams/tlip_printed_matrices.yaml"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string& json = result.out;
  const auto K = json_numbers(json, "lqr.controller.K");
  ASSERT_EQ(K.size(), 4u) << json;
  EXPECT_DOUBLE_EQ(K[0], -556.3);  // given, passed through
  ASSERT_EQ(json_numbers(json, "lqr.controller.eigenvalues").size(), 8u);
  const auto alpha = json_numbers(json, "saturation.gyro.alpha_min");
  ASSERT_EQ(alpha.size(), 1u) << json;
  EXPECT_NEAR(alpha[0], 0.9257, 5e-5);        // the issue: 0.9257
  EXPECT_NEAR(-1 / alpha[0], -1.080, 5e-4);   // the paper's -1.08 of equation (10)
  const auto bound = json_numbers(json, "saturation.gyro.amplitude_bound");
  ASSERT_EQ(bound.size(), 1u);
  EXPECT_NEAR(bound[0] * kDegreesPerRadian, 118.9, 0.05);  // alpha(A) inverted correctly
  const auto paper = json_numbers(json, "saturation.gyro.amplitude_bound_paper_convention");
  ASSERT_EQ(paper.size(), 1u);
  EXPECT_NEAR(paper[0], json_numbers(json, "saturation.gyro.level")[0] / alpha[0], 1e-12);
  // The paper rounds alpha_min to 0.93 before dividing: 100 / 0.93 = 107.5 deg/s.
  EXPECT_NEAR(100.0 / (std::round(alpha[0] * 100) / 100), 107.5, 0.05);
  const auto c = json_numbers(json, "switching.supervisor.coefficients");
  ASSERT_EQ(c.size(), 4u) << json;
  const double expected[] = {63.46, 10.12, 24.87, 4.72};  // papers.md (checked there); printed 63.5, 10.2, 24.9, 4.7
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(c[j], expected[j], 5e-3 + 1e-9) << "c" << j + 1;
  const auto threshold = json_numbers(json, "switching.supervisor.threshold");
  ASSERT_EQ(threshold.size(), 1u);
  EXPECT_DOUBLE_EQ(threshold[0], 1.86);
}

TEST(Analyze, WritesTheNyquistLocusAndItCrossesTheRealAxisAtMinusOneOverAlpha) {
  const std::string csv = ::testing::TempDir() + "nyquist.csv";
  const CommandResult result = run_rigflow("analyze --nyquist-csv " + csv + " " +
                                           source_path("diagrams/tlip_printed_matrices.yaml"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("alpha_min = 0.9256"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("paper's convention"), std::string::npos) << result.out;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "lqr,saturation,w,real,imag");
  // Equation (10): the locus crosses the negative real axis near -1.08.
  double previous_imag = 0, previous_real = 0, crossing = 0;
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string lqr, sat, w, re, im;
    std::getline(fields, lqr, ',');
    std::getline(fields, sat, ',');
    std::getline(fields, w, ',');
    std::getline(fields, re, ',');
    std::getline(fields, im, ',');
    const double real = std::stod(re), imag = std::stod(im);
    if (rows > 0 && previous_imag * imag < 0 && real < -1.0 && real < crossing) crossing = previous_real;
    previous_imag = imag;
    previous_real = real;
    ++rows;
  }
  EXPECT_GT(rows, 100);
  EXPECT_NEAR(crossing, -1.080, 0.01);
}

TEST(Analyze, ReportsTheDesignedGainOfTheFigureFourDiagram) {
  const CommandResult result = run_rigflow("analyze --json " + source_path("diagrams/tlip_momentum.yaml"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto K = json_numbers(result.out, "lqr.controller.K");
  ASSERT_EQ(K.size(), 4u);
  const double expected[] = {-555.5, -95.5, -217.0, -44.2};
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(K[j], expected[j], 0.05 + 1e-9);
  const auto eigenvalues = json_numbers(result.out, "lqr.controller.eigenvalues");
  ASSERT_EQ(eigenvalues.size(), 8u);
  for (int i = 0; i < 4; ++i) EXPECT_LT(eigenvalues[2 * i], 0);
}

// A dlqr: the eigenvalues of Ad - Bd K and their magnitudes, from the double integrator's ZOH in
// closed form and scipy's K (tests/framework/control/reference/dare_double_integrator_zoh.csv).
TEST(Analyze, ReportsTheDiscreteClosedLoopOfADlqr) {
  const CommandResult result = run_rigflow("analyze --json " + source_path("diagrams/dlqr_double_integrator.yaml"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const double h = 0.1;
  const Eigen::MatrixXd K =
      reference_matrix(read_reference_csv("tests/framework/control/reference/dare_double_integrator_zoh.csv").at(6));
  const Eigen::Matrix2d closed = (Eigen::Matrix2d() << 1, h, 0, 1).finished() - Eigen::Vector2d(h * h / 2, h) * K;
  const Eigen::Vector2cd expected = closed.eigenvalues();
  EXPECT_EQ(json_numbers(result.out, "lqr.controller.sample_period"), std::vector<double>{0.1});
  const auto magnitudes = json_numbers(result.out, "lqr.controller.eigenvalue_magnitudes");
  ASSERT_EQ(magnitudes.size(), 2u) << result.out;
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(magnitudes[i], std::abs(expected[i]), 1e-10);
    EXPECT_LT(magnitudes[i], 1.0);
  }
  const CommandResult text = run_rigflow("analyze " + source_path("diagrams/dlqr_double_integrator.yaml"));
  EXPECT_NE(text.out.find("closed-loop eigenvalues of Ad - Bd K"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("(inside the unit circle)"), std::string::npos) << text.out;
}

// A kalman_filter: the estimator poles eig(Ad - L C) and their magnitudes, from the double
// integrator's ZOH in closed form and scipy's L (tests/framework/control/reference/
// kalman_double_integrator.csv, row 11).
TEST(Analyze, ReportsTheEstimatorPolesOfAKalmanFilter) {
  const CommandResult result = run_rigflow("analyze --json " + source_path("diagrams/kalman_double_integrator.yaml"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const double h = 0.1;
  const Eigen::MatrixXd L =
      reference_matrix(read_reference_csv("tests/framework/control/reference/kalman_double_integrator.csv").at(11));
  ASSERT_EQ(L.rows(), 2);
  const Eigen::Matrix2d error_dynamics =
      (Eigen::Matrix2d() << 1, h, 0, 1).finished() - L * Eigen::RowVector2d(1, 0);
  const Eigen::Vector2cd expected = error_dynamics.eigenvalues();
  EXPECT_EQ(json_numbers(result.out, "estimator.filter.sample_period"), std::vector<double>{0.1});
  const auto gain = json_numbers(result.out, "estimator.filter.L");
  ASSERT_EQ(gain.size(), 2u) << result.out;
  EXPECT_NEAR(gain[0], L(0, 0), 1e-10);
  const auto magnitudes = json_numbers(result.out, "estimator.filter.pole_magnitudes");
  ASSERT_EQ(magnitudes.size(), 2u) << result.out;
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(magnitudes[i], std::abs(expected[i]), 1e-10);
  const CommandResult text = run_rigflow("analyze " + source_path("diagrams/kalman_double_integrator.yaml"));
  EXPECT_NE(text.out.find("estimator filter (kalman_filter)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("estimator poles, eigenvalues of Ad - L C"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("(inside the unit circle)"), std::string::npos) << text.out;
}

// A continuous luenberger_observer with placed poles -4 +- 2i: they are what analyze prints.
TEST(Analyze, ReportsThePlacedPolesOfALuenbergerObserver) {
  const std::string path = ::testing::TempDir() + "analyze_observer.yaml";
  std::ofstream(path) << "rigflow: 1\nname: observer\nblocks:\n"
                         "  u: {type: constant, value: [0]}\n  y: {type: constant, value: [0]}\n"
                         "  obs: {type: luenberger_observer, A: [[0, 1], [-2, -3]], B: [[0], [1]], C: [[1, 0]], "
                         "poles: [[-4, 2]]}\nwires: [u.out -> obs.u, y.out -> obs.y]\n";
  const CommandResult result = run_rigflow("analyze --json " + path);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto poles = json_numbers(result.out, "estimator.obs.poles");
  ASSERT_EQ(poles.size(), 4u) << result.out;
  EXPECT_NEAR(poles[0], -4, 1e-10);
  EXPECT_NEAR(poles[2], -4, 1e-10);
  EXPECT_NEAR(std::abs(poles[1]), 2, 1e-10);
  EXPECT_NEAR(poles[1], -poles[3], 1e-10);
  const CommandResult text = run_rigflow("analyze " + path);
  EXPECT_NE(text.out.find("estimator poles, eigenvalues of A - L C"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("(in the left half plane)"), std::string::npos) << text.out;
}

// A diagram with a pid around `plant` (a transfer_function num/den), writing it to a temporary file.
std::string pid_loop(const std::string& name, const std::string& pid, const std::string& num, const std::string& den) {
  const std::string path = ::testing::TempDir() + name + ".yaml";
  std::ofstream(path) << "rigflow: 1\nname: " << name << "\nblocks:\n"
                      << "  setpoint: {type: constant, value: 1}\n"
                      << "  controller: {type: pid, " << pid << "}\n"
                      << "  plant: {type: transfer_function, num: " << num << ", den: " << den << "}\n"
                      << "wires: [setpoint.out -> controller.r, plant.out -> controller.y, controller.u -> plant.in]\n"
                      << "simulation: {t_end: 5}\n";
  return path;
}

double only(const std::string& json, const std::string& key) {
  const auto values = json_numbers(json, key);
  EXPECT_EQ(values.size(), 1u) << key << " in " << json;
  return values.empty() ? NAN : values[0];
}

// A PI controller Kp = 2, Ki = 1 on the plant 1/(s + 1): L = (2s + 1) / (s (s + 1)), the same
// loop seen from the pid's output u or from the plant's output. By hand:
//   |L| = 1: 4w^2 + 1 = w^2 (w^2 + 1), so wc^2 = (3 + sqrt 13) / 2; PM = 90 + atan 2wc - atan wc;
//   the phase stays above -180 deg (no gain margin: null in JSON);
//   T = (2s + 1) / (s^2 + 3s + 1): |T|^2 = 1/2 at w^4 - w^2 - 1 = 0, a bandwidth of sqrt(golden
//   ratio); |T| falls from 1 at w = 0 (Mt = 1).
TEST(Analyze, ReportsTheMarginsOfAPidLoopFoundAutomaticallyAndAtANamedSignal) {
  const std::string path = pid_loop("analyze_pi_loop", "Kp: 2, Ki: 1", "[1]", "[1, 1]");
  const double wc = std::sqrt((3 + std::sqrt(13.0)) / 2);
  const double pm = 90 + (std::atan(2 * wc) - std::atan(wc)) * kDegreesPerRadian;
  for (const std::string& options : {std::string(""), std::string("--open-at plant.out "), std::string("--at initial ")}) {
    const CommandResult result = run_rigflow("analyze --json " + options + path);
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const std::string key = options.find("plant") != std::string::npos ? "loops.plant.out." : "loops.controller.u.";
    EXPECT_NEAR(only(result.out, key + "gain_crossover"), wc, 1e-6) << options;
    EXPECT_NEAR(only(result.out, key + "phase_margin"), pm, 1e-5) << options;
    EXPECT_NEAR(only(result.out, key + "delay_margin"), pm / kDegreesPerRadian / wc, 1e-6) << options;
    EXPECT_NE(result.out.find("\"" + key + "gain_margin\": null"), std::string::npos) << result.out;
    EXPECT_NEAR(only(result.out, key + "bandwidth"), std::sqrt((1 + std::sqrt(5.0)) / 2), 1e-6) << options;
    EXPECT_NEAR(only(result.out, key + "complementary_sensitivity_peak"), 1.0, 1e-4) << options;
  }
  const CommandResult both = run_rigflow("analyze --json --open-at controller.u --open-at plant.out " + path);
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_NEAR(only(both.out, "loops.controller.u.gain_crossover"), wc, 1e-6);
  EXPECT_NEAR(only(both.out, "loops.plant.out.gain_crossover"), wc, 1e-6);
  const CommandResult text = run_rigflow("analyze " + path);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("loop opened at controller.u"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("gain margin infinite"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("phase margin 1"), std::string::npos) << text.out;
}

// A proportional pid Kp = K on 1/(s (s + 1) (s + 2)): the phase reaches -180 deg at w = sqrt 2,
// where |L| = K/6: GM = 6/K = 3 for K = 2 (9.54 dB).
TEST(Analyze, ReportsTheGainMarginSixOverKOfAThirdOrderLoop) {
  const std::string path = pid_loop("analyze_type_one_loop", "Kp: 2", "[1]", "[1, 3, 2, 0]");
  const CommandResult result = run_rigflow("analyze --json --at initial " + path);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NEAR(only(result.out, "loops.controller.u.gain_margin"), 3.0, 1e-6);
  EXPECT_NEAR(only(result.out, "loops.controller.u.gain_margin_db"), 20 * std::log10(3.0), 1e-5);
  EXPECT_NEAR(only(result.out, "loops.controller.u.phase_crossover"), std::sqrt(2.0), 1e-6);
}

TEST(Analyze, OpenAtNamesAnUnknownSignalOrOneOnNoLoop) {
  const std::string path = pid_loop("analyze_bad_open_at", "Kp: 2, Ki: 1", "[1]", "[1, 1]");
  CommandResult result = run_rigflow("analyze --open-at contrller.u " + path);
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("no block called 'contrller' (did you mean 'controller'?)"), std::string::npos)
      << result.err;
  result = run_rigflow("analyze --open-at controller.v " + path);
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("has no output 'v'"), std::string::npos) << result.err;
  result = run_rigflow("analyze --open-at setpoint " + path);  // feeds the loop, is not on it
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("on no feedback loop"), std::string::npos) << result.err;
}

// dc_motor_pid starts 1 rad from its setpoint, with the pid at its 2 V limit: there the loop is
// open (a note, not an error); at the end of the run it is inside its limits and analysed.
// Reference: tests/diagrams/reference/dc_motor_pid_margins_reference.py builds L = C P from the
// motor's and the pid's transfer functions and solves its crossings with SciPy.
TEST(Analyze, DcMotorPidLoopMarginsMatchSciPyWhereItsLimitIsInactive) {
  const std::string path = source_path("diagrams/dc_motor_pid.yaml");
  CommandResult result = run_rigflow("analyze --at initial " + path);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("loop at controller.u: not analysed"), std::string::npos) << result.out;
  result = run_rigflow("analyze --json " + path);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto reference = read_reference_csv("tests/diagrams/reference/dc_motor_pid_margins.csv");
  ASSERT_EQ(reference.size(), 1u);
  ASSERT_EQ(reference[0].size(), 8u);
  const char* keys[] = {"gain_margin", "phase_crossover", "phase_margin", "gain_crossover",
                        "delay_margin", "sensitivity_peak", "complementary_sensitivity_peak", "bandwidth"};
  for (int i = 0; i < 8; ++i) {
    const double expected = reference[0][i];
    EXPECT_NEAR(only(result.out, std::string("loops.controller.u.") + keys[i]), expected, 1e-5 * expected) << keys[i];
  }
}

}  // namespace
}  // namespace rigflow::testing
