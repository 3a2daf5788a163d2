// The kalman_filter block against tests/framework/control/reference/kalman_reference.py: the
// steady-state gain against scipy.linalg.solve_discrete_are (A, B discretised by zero-order
// hold; Ad, Bd with feedthrough and a cross covariance), and the filtered estimate and the
// innovation, steady-state and time-varying, against the script's own filter on a stored
// input and measurement sequence. A noiseless loop checks the prediction error recursion
// (Ad - L C)^k in a simulated diagram, and the errors are placed.
#include "blocks/control/kalman_filter.h"

#include <cmath>
#include <sstream>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"
#include "tests/support/matrix_reference.h"
#include "tests/blocks/control/estimator_support.h"

namespace rigflow::testing {
namespace {

enum Row { kH, kA, kB, kAd, kBd, kC, kD, kQn, kRn, kN, kP, kL, kM, kP0, kX0, kU, kY, kXss, kEss, kXtv, kEtv };


// A filter on line 6 fed by constants of widths m (u) and p (y).
std::string filter_diagram(const std::string& parameters, int m = 1, int p = 1) {
  auto zeros = [](int n) {
    std::string s = "[0";
    for (int i = 1; i < n; ++i) s += ", 0";
    return s + "]";
  };
  return "rigflow: 1\nname: kalman\nblocks:\n  u: {type: constant, value: " + zeros(m) +
         "}\n  y: {type: constant, value: " + zeros(p) + "}\n  kf: {type: kalman_filter, " + parameters +
         "}\nwires: [u.out -> kf.u, y.out -> kf.y]\n";
}

TEST(KalmanFilter, SteadyStateGainFromAContinuousModelMatchesScipy) {
  const std::string f = "kalman_double_integrator.csv";
  auto compiled = compile_text(filter_diagram("period: 0.1, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0]], Qn: " +
                                              yaml_matrix(control_reference(f, kQn)) + ", Rn: 0.01"));
  const EstimatorDesign& d = estimator(compiled->diagram(), "kf");
  EXPECT_EQ(d.sample_period, 0.1);
  expect_matrix_near(d.A, control_reference(f, kAd), 1e-15);
  expect_matrix_near(d.B, control_reference(f, kBd), 1e-15);
  expect_matrix_near(d.L, control_reference(f, kL), 1e-10);
  EXPECT_LT((d.A - d.L * d.C).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
}

TEST(KalmanFilter, SteadyStateGainWithCrossCovarianceMatchesScipy) {
  const std::string f = "kalman_three_state_cross.csv";
  auto compiled = compile_text(filter_diagram("period: 0.02, Ad: " + yaml_matrix(control_reference(f, kAd)) +
                                                  ", Bd: " + yaml_matrix(control_reference(f, kBd)) +
                                                  ", C: " + yaml_matrix(control_reference(f, kC)) +
                                                  ", D: " + yaml_matrix(control_reference(f, kD)) +
                                                  ", Qn: " + yaml_matrix(control_reference(f, kQn)) +
                                                  ", Rn: " + yaml_matrix(control_reference(f, kRn)) +
                                                  ", N: " + yaml_matrix(control_reference(f, kN)),
                                              1, 2));
  expect_matrix_near(estimator(compiled->diagram(), "kf").L, control_reference(f, kL), 1e-10);
}

// Steps the block on the stored sequence and compares x_hat[k|k] and the innovation with the
// script's filter at every step.
void expect_filter_matches(const std::string& f, bool time_varying) {
  KalmanSettings s;
  s.model.sample_period = control_reference(f, kH)(0, 0);
  s.model.Ad = control_reference(f, kAd);
  s.model.Bd = control_reference(f, kBd);
  s.model.C = control_reference(f, kC);
  s.model.D = control_reference(f, kD);
  s.Qn = control_reference(f, kQn);
  s.Rn = control_reference(f, kRn);
  s.N = control_reference(f, kN);
  s.time_varying = time_varying;
  if (time_varying) s.P0 = control_reference(f, kP0);
  s.x0 = control_reference(f, kX0).row(0).transpose();
  KalmanFilter filter(s);
  BlockEvaluator evaluator(filter);
  const Eigen::MatrixXd U = control_reference(f, kU), Y = control_reference(f, kY);
  const Eigen::MatrixXd X = control_reference(f, time_varying ? kXtv : kXss), E = control_reference(f, time_varying ? kEtv : kEss);
  ASSERT_GT(U.rows(), 50);
  for (Eigen::Index k = 0; k < U.rows(); ++k) {
    evaluator.set_input(0, U.row(k).transpose());
    evaluator.set_input(1, Y.row(k).transpose());
    expect_matrix_near(evaluator.output(0).transpose(), X.row(k), 1e-10);
    expect_matrix_near(evaluator.output(1).transpose(), E.row(k), 1e-10);
    evaluator.update_discrete_state();
  }
}

TEST(KalmanFilter, SteadyStateEstimateMatchesAnIndependentFilter) {
  expect_filter_matches("kalman_double_integrator.csv", false);
  expect_filter_matches("kalman_three_state_cross.csv", false);
}

TEST(KalmanFilter, TimeVaryingEstimateMatchesAnIndependentFilter) {
  expect_filter_matches("kalman_double_integrator.csv", true);
  expect_filter_matches("kalman_three_state_cross.csv", true);
}

// diagrams/kalman_double_integrator.yaml: without noise and with a held (constant) input, the
// zero-order-hold model is exact, so the prediction error is e[k|k-1] = (Ad - L C)^k e[0] and
// the filtered one (I - M C) e[k|k-1], M = P C^T (C P C^T + Rn)^-1 (scipy's P and M).
TEST(KalmanFilter, NoiselessLoopFollowsTheErrorRecursion) {
  const std::string f = "kalman_double_integrator.csv";
  auto compiled = compile_file(source_path("diagrams/kalman_double_integrator.yaml"));
  const EstimatorDesign& d = estimator(compiled->diagram(), "filter");
  expect_matrix_near(d.L, control_reference(f, kL), 1e-10);
  const Eigen::Matrix2d F = d.A - d.L * d.C;
  const Eigen::Matrix2d I_MC = Eigen::Matrix2d::Identity() - control_reference(f, kM) * d.C;
  const ResultTable table = simulate(*compiled);
  const auto h1 = table.series("filter.x_hat[0]"), h2 = table.series("filter.x_hat[1]");
  const auto innovation = table.series("filter.innovation[0]");
  const double h = 0.1;
  int checked = 0;
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const double k = std::floor(t / h + 1e-9);
    if (std::abs(t - k * h) < 1e-9) continue;  // rows between hits hold the values of hit k
    const double tk = k * h;
    const Eigen::Vector2d x_k(1 - 0.5 * tk + 0.1 * tk * tk, -0.5 + 0.2 * tk);  // u = 0.2 held
    Eigen::Vector2d e(1, -0.5);  // x(0) - x_hat[0|-1], x_hat[0|-1] = 0
    for (int i = 0; i < static_cast<int>(k); ++i) e = F * e;
    const Eigen::Vector2d filtered = x_k - I_MC * e;
    EXPECT_NEAR(h1[r], filtered[0], 1e-8) << "t = " << t;
    EXPECT_NEAR(h2[r], filtered[1], 1e-8) << "t = " << t;
    EXPECT_NEAR(innovation[r], e[0], 1e-8) << "t = " << t;
    ++checked;
  }
  EXPECT_EQ(checked, 40);
}

TEST(KalmanFilter, ReportsBadParametersAtTheBlock) {
  const std::string model = "period: 0.1, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0]], ";
  std::string error = load_error(filter_diagram("A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0]], Qn: [1, 1], Rn: 1"));
  EXPECT_NE(error.find("missing required parameter 'period'"), std::string::npos) << error;
  // The velocity alone does not see the position, a mode at 1.
  error = load_error(filter_diagram("period: 0.1, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[0, 1]], Qn: [1, 1], Rn: 1"));
  EXPECT_NE(error.find("(A, C) is not detectable: the mode at eigenvalue 1 (|lambda| = 1.000000 >= 1) is not seen"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("test.yaml:6:3"), std::string::npos) << error;
  error = load_error(filter_diagram(model + "Qn: [1, 1, 1], Rn: 1"));
  EXPECT_NE(error.find("'Qn' must be 2x2 (or a row of 2 variances), it is 3x3"), std::string::npos) << error;
  error = load_error(filter_diagram(model + "Qn: [1, 1], Rn: 0"));
  EXPECT_NE(error.find("'Rn' must be positive definite"), std::string::npos) << error;
  error = load_error(filter_diagram(model + "Qn: [[1, 2], [0, 1]], Rn: 1"));
  EXPECT_NE(error.find("'Qn' must be symmetric"), std::string::npos) << error;
  error = load_error(filter_diagram(model + "Qn: [1, 1], Rn: 1, gain: time_varying"));
  EXPECT_NE(error.find("the time-varying filter needs 'P0'"), std::string::npos) << error;
  error = load_error(filter_diagram(model + "Qn: [1, 1], Rn: 1, P0: [1, 1]"));
  EXPECT_NE(error.find("'P0' is only used by the time-varying filter"), std::string::npos) << error;
  error = load_error(filter_diagram(model + "Qn: [1, 1], Rn: 1, gain: adaptive"));
  EXPECT_NE(error.find("'gain' must be steady_state or time_varying, not 'adaptive'"), std::string::npos) << error;
  EXPECT_NE(error.find("test.yaml:6:"), std::string::npos) << error;
  error = load_error(filter_diagram(model + "Qn: [1, 1], Rn: 1, N: [[1, 0]]"));
  EXPECT_NE(error.find("'N' must be 2x1, it is 1x2"), std::string::npos) << error;
  error = load_error(filter_diagram(model + "Qn: [1, 1], Rn: 1, x0: [1, 2, 3]"));
  EXPECT_NE(error.find("'x0' must have 2 values"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigflow::testing
