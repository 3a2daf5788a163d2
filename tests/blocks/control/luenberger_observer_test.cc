// The luenberger_observer block: its placed gain gives A - L C the requested eigenvalues
// (continuous and discrete, robust and Ackermann), a simulated observer's error follows the
// closed-form error dynamics e(t) = exp((A - L C) t) e(0) (continuous) and e[k] = (Ad - L C)^k e[0]
// (discrete), and its errors are placed.
#include "blocks/control/luenberger_observer.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "tests/blocks/control/estimator_support.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// The sorted real parts and |imaginary parts| of eig(M), to compare with a pole list.
std::vector<std::pair<double, double>> spectrum(const Eigen::MatrixXd& M) {
  std::vector<std::pair<double, double>> out;
  const Eigen::VectorXcd e = M.eigenvalues();
  for (Eigen::Index i = 0; i < e.size(); ++i) out.emplace_back(e[i].real(), std::abs(e[i].imag()));
  std::sort(out.begin(), out.end());
  return out;
}

void expect_spectrum(const Eigen::MatrixXd& M, std::vector<std::pair<double, double>> want, double tolerance) {
  std::sort(want.begin(), want.end());
  const auto got = spectrum(M);
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i].first, want[i].first, tolerance) << i;
    EXPECT_NEAR(got[i].second, want[i].second, tolerance) << i;
  }
}

// An observer (on line 6) fed by constants: u of width 1, y of width `outputs`.
std::string observer_diagram(const std::string& parameters, int outputs = 1) {
  std::string y = "[0";
  for (int i = 1; i < outputs; ++i) y += ", 0";
  return "rigflow: 1\nname: observer\nblocks:\n  u: {type: constant, value: [0]}\n  y: {type: constant, value: " + y +
         "]}\n  obs: {type: luenberger_observer, " + parameters + "}\nwires: [u.out -> obs.u, y.out -> obs.y]\n";
}

TEST(LuenbergerObserver, PlacedPolesAreTheEigenvaluesOfAMinusLC) {
  // A third-order chain measured at its first state: one output, so Ackermann applies too.
  const std::string model = "A: [[0, 1, 0], [0, 0, 1], [2, -1, -2]], B: [[0], [0], [1]], C: [[1, 0, 0]]";
  for (const std::string method : {"robust", "ackermann"}) {
    auto compiled = compile_text(observer_diagram(model + ", poles: [-6, [-4, 3]], method: " + method));
    const EstimatorDesign& d = estimator(compiled->diagram(), "obs");
    EXPECT_FALSE(d.is_discrete());
    expect_spectrum(d.A - d.L * d.C, {{-6, 0}, {-4, 3}, {-4, 3}}, 1e-9);
  }
  // Discrete, on the zero-order hold of the double integrator at 0.1 s: Ad = [[1, h], [0, 1]].
  auto compiled = compile_text(observer_diagram(
      "period: 0.1, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0]], poles: [[0.5, 0.2]]"));
  const EstimatorDesign& d = estimator(compiled->diagram(), "obs");
  EXPECT_TRUE(d.is_discrete());
  EXPECT_NEAR((d.A - (Eigen::Matrix2d() << 1, 0.1, 0, 1).finished()).norm(), 0.0, 1e-15);
  expect_spectrum(d.A - d.L * d.C, {{0.5, 0.2}, {0.5, 0.2}}, 1e-12);
  // Two measurements: the robust method places a pole twice (rank(C) = 2).
  auto two = compile_text(observer_diagram(
      "A: [[0, 1, 0], [-1, 0, 1], [0, 0, -2]], B: [[0], [0], [1]], C: [[1, 0, 0], [0, 0, 1]], poles: [-3, -3, -7]",
      2));
  const EstimatorDesign& d2 = estimator(two->diagram(), "obs");
  expect_spectrum(d2.A - d2.L * d2.C, {{-3, 0}, {-3, 0}, {-7, 0}}, 1e-6);
}

// The plant x' = A x + B u, y = C x with A = [[0, 1], [-2, -3]], C = [1, 0], started at x(0) =
// [1, -1] while the observer starts at 0 with poles -4 and -5. The error e = x - x_hat obeys
// e' = F e, F = A - L C with eigenvalues -4 and -5, so (Sylvester's formula)
//   exp(F t) = (F + 5 I) e^{-4 t} - (F + 4 I) e^{-5 t}.
TEST(LuenbergerObserver, ContinuousErrorDecaysAsTheErrorDynamics) {
  auto compiled = compile_text(R"(
rigflow: 1
name: continuous_observer
blocks:
  u: {type: sine, amplitude: 1, frequency: 0.3}
  plant: {type: state_space, A: [[0, 1], [-2, -3]], B: [[0], [1]], C: [[1, 0], [0, 1]], D: [[0], [0]], x0: [1, -1]}
  obs: {type: luenberger_observer, A: [[0, 1], [-2, -3]], B: [[0], [1]], C: [[1, 0]], poles: [-4, -5]}
wires: [u.out -> plant.in, u.out -> obs.u, "plant.out[0] -> obs.y"]
log: [plant.out, obs.x_hat, obs.y_hat]
simulation: {t_end: 3, dt_out: 0.05, solver: {method: bdf, rtol: 1e-10, atol: 1e-12}}
)");
  const EstimatorDesign& d = estimator(compiled->diagram(), "obs");
  const Eigen::Matrix2d F = d.A - d.L * d.C;
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  const ResultTable table = simulate(*compiled);
  const auto x1 = table.series("plant.out[0]"), x2 = table.series("plant.out[1]");
  const auto h1 = table.series("obs.x_hat[0]"), h2 = table.series("obs.x_hat[1]"), yh = table.series("obs.y_hat[0]");
  ASSERT_EQ(table.rows(), 61);
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const Eigen::Vector2d e = ((F + 5 * I) * std::exp(-4 * t) - (F + 4 * I) * std::exp(-5 * t)) * Eigen::Vector2d(1, -1);
    EXPECT_NEAR(x1[r] - h1[r], e[0], 1e-7) << "t = " << t;
    EXPECT_NEAR(x2[r] - h2[r], e[1], 1e-7) << "t = " << t;
    EXPECT_NEAR(yh[r], h1[r], 1e-15);
  }
  EXPECT_LT(std::abs(x1.back() - h1.back()), 1e-4);
}

// The same plant sampled: a continuous double integrator with a constant input (so its
// zero-order hold model is exact at the hits), observed at h = 0.1 with the poles 0.3 and 0.6
// placed by Ackermann. Between hits the output holds x_hat[k], and x[k] - x_hat[k] =
// (Ad - L C)^k e[0].
TEST(LuenbergerObserver, DiscreteErrorFollowsTheRecursion) {
  const double h = 0.1;
  auto compiled = compile_text(R"(
rigflow: 1
name: discrete_observer
blocks:
  u: {type: constant, value: [0.4]}
  plant: {type: state_space, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0], [0, 1]], D: [[0], [0]], x0: [1, -0.5]}
  obs: {type: luenberger_observer, period: 0.1, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0]], poles: [0.3, 0.6],
        method: ackermann, x0: [0.2, 0]}
wires: [u.out -> plant.in, u.out -> obs.u, "plant.out[0] -> obs.y"]
log: [plant.out, obs.x_hat]
simulation: {t_end: 2, dt_out: 0.05, solver: {method: bdf, rtol: 1e-11, atol: 1e-13}}
)");
  const EstimatorDesign& d = estimator(compiled->diagram(), "obs");
  // L in closed form: Ad - L C = [[1 - l1, h], [-l2, 1]] must have trace 2 - l1 = 0.3 + 0.6 and
  // determinant 1 - l1 + h l2 = 0.3 * 0.6, so l1 = 1.1 and l2 = 2.8.
  EXPECT_NEAR(d.L(0, 0), 1.1, 1e-12);
  EXPECT_NEAR(d.L(1, 0), 2.8, 1e-11);
  const Eigen::Matrix2d F = d.A - d.L * d.C;
  const ResultTable table = simulate(*compiled);
  const auto h1 = table.series("obs.x_hat[0]"), h2 = table.series("obs.x_hat[1]");
  int checked = 0;
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const double k = std::floor(t / h + 1e-9);
    if (std::abs(t - k * h) < 1e-9) continue;  // at a hit: checked from the rows in between
    // Held x_hat[k]; the plant's state at t_k is the exact solution with the constant input.
    const double tk = k * h;
    const Eigen::Vector2d x_k(1 - 0.5 * tk + 0.2 * tk * tk, -0.5 + 0.4 * tk);
    Eigen::Vector2d e(1 - 0.2, -0.5);
    for (int i = 0; i < static_cast<int>(k); ++i) e = F * e;
    EXPECT_NEAR(h1[r], x_k[0] - e[0], 1e-8) << "t = " << t;
    EXPECT_NEAR(h2[r], x_k[1] - e[1], 1e-8) << "t = " << t;
    ++checked;
  }
  EXPECT_EQ(checked, 20);
}

TEST(LuenbergerObserver, ReportsBadParametersAtTheBlock) {
  const std::string model = "A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0]]";
  std::string error = load_error(observer_diagram(model + ", L: [[1], [2]], poles: [-1, -2]"));
  EXPECT_NE(error.find("give either 'L' or 'poles', not both"), std::string::npos) << error;
  EXPECT_NE(error.find("test.yaml:6:3"), std::string::npos) << error;
  error = load_error(observer_diagram(model));
  EXPECT_NE(error.find("give the observer gain 'L' or its 'poles'"), std::string::npos) << error;
  error = load_error(observer_diagram(model + ", L: [[1, 2]]"));
  EXPECT_NE(error.find("'L' must be 2x1 (states x measurements), it is 1x2"), std::string::npos) << error;
  error = load_error(observer_diagram(model + ", poles: [-1, -2], method: kautsky"));
  EXPECT_NE(error.find("the placement method must be 'ackermann' or 'robust', not 'kautsky'"), std::string::npos)
      << error;
  EXPECT_NE(error.find("test.yaml:6:"), std::string::npos) << error;
  error = load_error(observer_diagram(model + ", L: [[1], [2]], method: robust"));
  EXPECT_NE(error.find("'method' places 'poles'"), std::string::npos) << error;
  error = load_error(observer_diagram(model + ", poles: [-1, [2, 0]]"));
  EXPECT_NE(error.find("needs im != 0"), std::string::npos) << error;
  error = load_error(observer_diagram(model + ", poles: [-1]"));
  EXPECT_NE(error.find("1 poles given, but the model has 2 states"), std::string::npos) << error;
  // Measuring the velocity of a double integrator cannot see its position.
  error = load_error(observer_diagram("A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[0, 1]], poles: [-1, -2]"));
  EXPECT_NE(error.find("(A, C) is not observable: the mode at eigenvalue 0 cannot be moved by C"), std::string::npos)
      << error;
  error = load_error(observer_diagram("Ad: [[1, 0.1], [0, 1]], Bd: [[0], [1]], C: [[1, 0]], poles: [0.1, 0.2]"));
  EXPECT_NE(error.find("'Ad' and 'Bd' are a discrete model: give 'period'"), std::string::npos) << error;
  error = load_error(observer_diagram("period: -1, " + model + ", poles: [0.1, 0.2]"));
  EXPECT_NE(error.find("'period' must be positive and finite, or 0 for the continuous observer"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace rigflow::testing
