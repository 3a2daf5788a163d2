// The estimators' plant route (blocks/control/estimator_plant.h): kalman_filter and
// luenberger_observer given `plant: NAME` and `fix:` design on the plant trimmed and linearised
// at its operating point. The reference model is paper 000's pendulum (tlip) trimmed at
// theta2 = -20 deg, linearised without rigflow by tests/diagrams/reference/
// tlip_discrete_lqr_reference.py (the model of equation (1) written in numpy, complex-step
// derivatives; equation (4), cos form: theta1 = 0.135607 rad, V0 = 0.4015 V, checked there and
// in ../shared/notes/papers.md). The same filter given those A, B must design the same model
// and gain; a loop run at the trim must keep the estimate at the operating point (the offsets
// of the deviation form); sizes that disagree with the plant and an unknown plant are placed
// errors.
#include <cmath>
#include <sstream>

#include "blocks/control/estimator_plant.h"
#include "framework/control/c2d.h"
#include "tests/support/matrix_reference.h"
#include "tests/support/test_support.h"
#include "tests/support/tlip_reference.h"

namespace rigflow::testing {
namespace estimator_plant {

const std::string kReference = "tests/diagrams/reference/tlip_discrete_lqr.csv";
enum Row { kH, kA, kB };
const std::string kMeasured = "C: [[1, 0, 0, 0], [0, 0, 1, 0]]";

const EstimatorDesign& estimator(const Diagram& diagram, const std::string& name) {
  const auto* design = dynamic_cast<const EstimatorDesign*>(diagram.design(diagram.block_index(name)));
  if (!design) throw std::invalid_argument("block '" + name + "' has no estimator design");
  return *design;
}

std::string number(double value) {
  std::ostringstream s;
  s.precision(17);
  s << value;
  return s.str();
}

// V0 = (R / Kt) M5 sin(theta1 + theta2) at the trim (papers.md, after equation (4)).
std::string trim_voltage() {
  const TlipParameters p;
  const TlipCoefficients c = tlip_coefficients(p);
  const std::array<double, 4> x = tlip_equilibrium();
  return number(p.R / p.Kt * c.M5 * std::sin(x[0] + x[2]));
}

// The trim state, theta1 moved by `theta1_offset`.
std::string trim_state(double theta1_offset = 0.0) {
  const std::array<double, 4> x = tlip_equilibrium();
  return "[" + number(x[0] + theta1_offset) + ", 0, " + number(x[2]) + ", 0]";
}

// The pendulum held at its trim voltage V0, its angles measured by `estimator` (a
// kalman_filter or luenberger_observer written as "type: ..., parameters").
std::string pendulum_diagram(const std::string& estimator, const std::string& initial = "") {
  const std::string voltage = trim_voltage();
  return "rigflow: 1\nname: estimator_plant\nblocks:\n  plant: {type: tlip" +
         (initial.empty() ? std::string() : ", initial: " + initial) + "}\n  V: {type: constant, value: [" + voltage +
         "]}\n  angles: {type: selector, indices: [0, 2]}\n  estimator: {" + estimator +
         "}\nwires: [V.out -> plant.V, V.out -> estimator.u, plant.x -> angles.in, angles.out -> estimator.y]\n"
         "simulation: {t_end: 0.5, dt_out: 0.01}\n";
}

const std::string kKalman =
    "type: kalman_filter, period: 1 ms, " + kMeasured + ", Qn: [1e-6, 1e-4, 1e-6, 1e-4], Rn: [1e-6, 1e-6]";
const std::string kObserver = "type: luenberger_observer, " + kMeasured + ", poles: [-20, -21, -22, -23]";
const std::string kDiscreteObserver =
    "type: luenberger_observer, period: 1 ms, " + kMeasured + ", poles: [0.98, 0.97, 0.96, 0.95]";

TEST(EstimatorPlant, KalmanFilterDesignsOnTheLinearisedPlantAsOnItsMatrices) {
  const double h = reference_row(kReference, kH)(0, 0);
  ASSERT_EQ(h, 1e-3);
  const Eigen::MatrixXd A = reference_row(kReference, kA), B = reference_row(kReference, kB);
  auto from_plant = compile_text(pendulum_diagram(kKalman + ", plant: plant, fix: {theta2: -20 deg}"));
  auto from_matrices = compile_text(pendulum_diagram(kKalman + ", A: " + yaml_matrix(A) + ", B: " + yaml_matrix(B)));
  const EstimatorDesign& p = estimator(from_plant->diagram(), "estimator");
  const EstimatorDesign& m = estimator(from_matrices->diagram(), "estimator");
  EXPECT_EQ(p.sample_period, 1e-3);
  // The discretised model: ZOH of the reference linearisation.
  const control::StateSpaceModel zoh = control::c2d({A, B, {}, {}}, h);
  expect_matrix_near(p.A, zoh.A, 1e-8);
  expect_matrix_near(p.B, zoh.B, 1e-8);
  expect_matrix_near(p.C, m.C, 0.0);
  expect_matrix_near(p.L, m.L, 1e-6 * m.L.lpNorm<Eigen::Infinity>());
  EXPECT_LT((p.A - p.L * p.C).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
}

TEST(EstimatorPlant, ObserverDesignsOnTheLinearisedPlantAsOnItsMatrices) {
  const Eigen::MatrixXd A = reference_row(kReference, kA), B = reference_row(kReference, kB);
  auto from_plant = compile_text(pendulum_diagram(kObserver + ", plant: plant, fix: {theta2: -20 deg}"));
  auto from_matrices = compile_text(pendulum_diagram(kObserver + ", A: " + yaml_matrix(A) + ", B: " + yaml_matrix(B)));
  const EstimatorDesign& p = estimator(from_plant->diagram(), "estimator");
  const EstimatorDesign& m = estimator(from_matrices->diagram(), "estimator");
  EXPECT_FALSE(p.is_discrete());
  expect_matrix_near(p.A, A, 1e-6 * A.lpNorm<Eigen::Infinity>());
  expect_matrix_near(p.B, B, 1e-6 * B.lpNorm<Eigen::Infinity>());
  expect_matrix_near(p.L, m.L, 1e-5 * m.L.lpNorm<Eigen::Infinity>());
  Eigen::VectorXd poles = (p.A - p.L * p.C).eigenvalues().real();
  std::sort(poles.data(), poles.data() + poles.size());
  expect_matrix_near(poles, vec({-23, -22, -21, -20}), 1e-6);
}

// At the trim, with its input V0, the plant stays put: the estimate, which starts at the
// operating point, must stay there too (y - y_op = 0 and u - u_op = 0 in deviations).
TEST(EstimatorPlant, EstimateStaysAtTheOperatingPointOfATrimmedPlant) {
  const std::array<double, 4> x = tlip_equilibrium();
  for (const std::string& estimator :
       {kKalman + ", plant: plant, fix: {theta2: -20 deg}", kObserver + ", plant: plant, fix: {theta2: -20 deg}",
        kDiscreteObserver + ", plant: plant, fix: {theta2: -20 deg}"}) {
    const std::string text = pendulum_diagram(estimator, trim_state());
    auto table = simulate_text(text.substr(0, text.find("simulation:")) + "log: [estimator.x_hat]\n" +
                               "simulation: {t_end: 0.5, dt_out: 0.01}\n");
    for (int i = 0; i < 4; ++i)
      for (double value : table.series("estimator.x_hat[" + std::to_string(i) + "]"))
        EXPECT_NEAR(value, x[i], 1e-5) << estimator << ", element " << i;
  }
}

// Off the trim, the linear estimator on the linearised plant follows the nonlinear one closely
// while the deviation is small: the pendulum starts 0.5 mrad off in theta1 and the estimate at
// the trim (the Kalman filter's output already uses the first measurement); within 0.3 s the
// errors fall well below the deviation.
TEST(EstimatorPlant, EstimateConvergesToAPlantNearItsTrim) {
  const std::array<double, 4> x = tlip_equilibrium();
  for (const std::string& estimator :
       {kKalman + ", plant: plant, fix: {theta2: -20 deg}", kObserver + ", plant: plant, fix: {theta2: -20 deg}",
        kDiscreteObserver + ", plant: plant, fix: {theta2: -20 deg}"}) {
    const std::string text = pendulum_diagram(estimator, trim_state(5e-4));
    auto table = simulate_text(text.substr(0, text.find("simulation:")) + "log: [plant.x, estimator.x_hat]\n" +
                               "simulation: {t_end: 0.3, dt_out: 0.01}\n");
    const bool kalman = estimator.find("kalman") != std::string::npos;
    const auto truth = table.series("plant.x[0]"), estimate = table.series("estimator.x_hat[0]");
    const auto rate = table.series("plant.x[1]"), rate_estimate = table.series("estimator.x_hat[1]");
    if (!kalman) {
      EXPECT_NEAR(estimate.front(), x[0], 1e-12) << estimator;
    }
    EXPECT_LT(std::abs(truth.back() - estimate.back()), 0.02 * std::abs(truth.back() - x[0])) << estimator;
    EXPECT_LT(std::abs(rate.back() - rate_estimate.back()), 0.05 * std::abs(rate.back())) << estimator;
  }
}

TEST(EstimatorPlant, ReportsAWrongPlantAndSizesAtTheBlock) {
  // The estimator is on line 7 of the diagram.
  std::string error = load_error(pendulum_diagram(kKalman + ", plant: pendulum"));
  EXPECT_NE(error.find("test.yaml:7:3"), std::string::npos) << error;
  EXPECT_NE(error.find("pendulum"), std::string::npos) << error;
  error = load_error(pendulum_diagram(
      "type: kalman_filter, period: 1 ms, C: [[1, 0, 0], [0, 1, 0]], Qn: [1, 1, 1], Rn: [1, 1], plant: plant"));
  EXPECT_NE(error.find("test.yaml:7:3"), std::string::npos) << error;
  EXPECT_NE(error.find("'C' has 3 columns but plant 'plant' has 4 states"), std::string::npos) << error;
  // u_op sets the width of u, which the wire then contradicts.
  error = load_error(pendulum_diagram(kObserver + ", plant: plant, u_op: [0.4, 0]"));
  EXPECT_NE(error.find("estimator.u has width 2"), std::string::npos) << error;
  error = load_error(pendulum_diagram(kObserver + ", plant: V"));
  EXPECT_NE(error.find("block 'V' has no continuous state"), std::string::npos) << error;
  error = load_error(pendulum_diagram(kKalman + ", plant: plant, A: [[0]], B: [[1]]"));
  EXPECT_NE(error.find("give either 'plant' or the model matrices, not both ('A')"), std::string::npos) << error;
  error = load_error(pendulum_diagram(kKalman + ", plant: plant, x0: [0, 0, 0, 0]"));
  EXPECT_NE(error.find("with 'plant' the first prediction is the operating point"), std::string::npos) << error;
  error = load_error(pendulum_diagram(kObserver + ", A: [[0]], B: [[1]], fix: {theta2: 0}"));
  EXPECT_NE(error.find("'fix' needs 'plant'"), std::string::npos) << error;
  error = load_error(pendulum_diagram("type: luenberger_observer, poles: [-1], plant: plant"));
  EXPECT_NE(error.find("with 'plant', give the measurement matrix 'C'"), std::string::npos) << error;
  error = load_error(pendulum_diagram(kObserver + ", plant: plant, fix: {theta9: 0}"));
  EXPECT_NE(error.find("test.yaml:7:3"), std::string::npos) << error;
  EXPECT_NE(error.find("theta9"), std::string::npos) << error;
}

}  // namespace estimator_plant
}  // namespace rigflow::testing
