// kalman_filter's `bias_on` (estimator_model.h): on the plant route, one constant bias state per
// listed measurement row. Reference: tests/blocks/control/reference/kalman_bias_reference.py,
// which augments the pendulum's linearisation of tlip_discrete_lqr_reference.py (its own numpy
// model) with a bias on the gyro row, discretises it by ZOH (scipy cont2discrete) and takes the
// gain from scipy's solve_discrete_are, with diagrams/tlip_estimated.yaml's Qn and Rn.
#include <string>

#include "tests/support/matrix_reference.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace kalman_bias {

// The diagram has hwio sensor blocks.
std::unique_ptr<CompiledDiagram> compile_with_sensors(const std::string& relative, const LoadOptions& options = {}) {
  return compile_file_with_hwio(source_path(relative), options);
}

const std::string kReference = "tests/blocks/control/reference/kalman_bias.csv";
enum Row { kQn, kRn, kAd, kBd, kC, kL, kM, kMagnitudes };

TEST(KalmanBias, AugmentedFilterOfThePendulumAgreesWithScipy) {
  // The script's filter reads its measurement at once: the diagram's filter without its
  // measurement_delay (kalman_delay_test.cc checks that part).
  LoadOptions undelayed;
  undelayed.overrides["filter.measurement_delay"] = "0";
  auto compiled = compile_with_sensors("diagrams/tlip_estimated.yaml", undelayed);
  const Diagram& diagram = compiled->diagram();
  const auto* d = dynamic_cast<const EstimatorDesign*>(diagram.design(diagram.block_index("filter")));
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->A.rows(), 5);
  // rigflow linearises by finite differences, the script by complex steps.
  expect_matrix_near(d->A, reference_row(kReference, kAd), 1e-6);
  expect_matrix_near(d->B, reference_row(kReference, kBd), 1e-8);
  expect_matrix_near(d->C, reference_row(kReference, kC), 0.0);
  const Eigen::MatrixXd L = reference_row(kReference, kL);
  expect_matrix_near(d->L, L, 1e-4 * L.lpNorm<Eigen::Infinity>());
  // The bias column of Ad is the identity's: the bias is constant between samples.
  EXPECT_EQ(d->A(4, 4), 1.0);
  EXPECT_EQ(d->A.col(4).head(4).norm(), 0.0);
}

std::string filter_diagram(const std::string& extra) {
  return "rigflow: 1\nname: kalman_bias\nblocks:\n  plant: {type: tlip}\n  V: {type: constant, value: [0.4]}\n"
         "  angles: {type: selector, indices: [2, 1]}\n"
         "  filter: {type: kalman_filter, period: 1 ms, plant: plant, fix: {theta2: -20 deg}, "
         "C: [[0, 0, 1, 0], [0, 1, 0, 0]], Rn: [1e-10, 1e-5], " +
         extra +
         "}\nwires: [V.out -> plant.V, V.out -> filter.u, plant.x -> angles.in, angles.out -> filter.y]\n";
}

TEST(KalmanBias, BadRowsArePlacedErrors) {
  // The filter is on line 7.
  std::string error = load_error(filter_diagram("bias_on: [2], Qn: [1, 1, 1, 1, 1]"));
  EXPECT_NE(error.find("test.yaml:7:3"), std::string::npos) << error;
  EXPECT_NE(error.find("'bias_on' lists row 2 but 'C' has rows 0..1"), std::string::npos) << error;
  error = load_error(filter_diagram("bias_on: [1, 1], Qn: [1, 1, 1, 1, 1, 1]"));
  EXPECT_NE(error.find("'bias_on' lists row 1 twice"), std::string::npos) << error;
  error = load_error(filter_diagram("bias_on: [0.5], Qn: [1, 1, 1, 1, 1]"));
  EXPECT_NE(error.find("whole numbers"), std::string::npos) << error;
  // Qn is sized for the augmented state.
  error = load_error(filter_diagram("bias_on: [1], Qn: [1, 1, 1, 1]"));
  EXPECT_NE(error.find("Qn"), std::string::npos) << error;
  error = load_error(
      "rigflow: 1\nname: kalman_bias\nblocks:\n  u: {type: constant, value: [0]}\n"
      "  filter: {type: kalman_filter, period: 1, A: [[0]], B: [[1]], C: [[1]], Qn: [[1]], Rn: [[1]], bias_on: [0]}\n"
      "wires: [u.out -> filter.u, u.out -> filter.y]\n");
  EXPECT_NE(error.find("test.yaml:5:105"), std::string::npos) << error;  // at the key
  EXPECT_NE(error.find("'bias_on' is for the 'plant' route"), std::string::npos) << error;
}

}  // namespace kalman_bias
}  // namespace rigflow::testing
