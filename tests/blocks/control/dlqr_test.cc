// The dlqr block: its gain from each model route (Ad, Bd; A, B by zero-order hold; a trimmed
// plant) against scipy (tests/framework/control/reference/c2d_dare_reference.py), a loop around a
// double integrator against the discrete recursion at the sample instants, the held output, and
// its errors.
#include "blocks/control/dlqr.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"
#include "tests/support/matrix_reference.h"

namespace rigflow::testing {
namespace {



// The double integrator, its period and the dare_double_integrator_zoh problem's Q and R.
const char* kDoubleIntegratorCost = "Q: [1, 0.5], R: 0.2";

TEST(Dlqr, ContinuousModelIsDiscretisedByZeroOrderHold) {
  const double h = control_reference("c2d_double_integrator_zoh.csv", 0)(0, 0);
  auto compiled = compile_text(R"(
rigflow: 1
name: dlqr_from_a_b
blocks:
  state: {type: constant, value: [0, 0]}
  controller: {type: dlqr, period: )" + std::to_string(h) +
                               ", A: [[0, 1], [0, 0]], B: [[0], [1]], " + kDoubleIntegratorCost + R"(}
wires: [state.out -> controller.x]
)");
  const StateFeedbackDesign& design = state_feedback(compiled->diagram(), "controller");
  EXPECT_TRUE(design.is_discrete());
  EXPECT_EQ(design.sample_period, h);
  EXPECT_TRUE(design.designed);
  // Ad = [[1, h], [0, 1]], Bd = [h^2/2, h] in closed form, and K as scipy computes it.
  expect_matrix_near(design.A, (Eigen::Matrix2d() << 1, h, 0, 1).finished(), 1e-15);
  expect_matrix_near(design.B, Eigen::Vector2d(h * h / 2, h), 1e-15);
  expect_matrix_near(design.K, control_reference("dare_double_integrator_zoh.csv", 6), 1e-10);
  EXPECT_LT((design.A - design.B * design.K).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
  EXPECT_EQ(compiled->diagram().block(compiled->diagram().block_index("controller")).sample_period(), h);
}

TEST(Dlqr, DiscreteModelWithCrossTermMatchesScipy) {
  const std::string file = "dare_four_state_zoh_cross.csv";
  auto compiled = compile_text("rigflow: 1\nname: dlqr_ad_bd\nblocks:\n  state: {type: constant, value: [0, 0, 0, 0]}\n"
                               "  controller: {type: dlqr, period: 0.05, Ad: " +
                               yaml_matrix(control_reference(file, 0)) + ", Bd: " + yaml_matrix(control_reference(file, 1)) +
                               ", Q: " + yaml_matrix(control_reference(file, 2)) + ", R: " + yaml_matrix(control_reference(file, 3)) +
                               ", N: " + yaml_matrix(control_reference(file, 4)) + "}\nwires: [state.out -> controller.x]\n");
  const StateFeedbackDesign& design = state_feedback(compiled->diagram(), "controller");
  expect_matrix_near(design.K, control_reference(file, 6), 1e-10);
  ASSERT_EQ(design.u0.size(), 2);
}

TEST(Dlqr, PlantIsLinearisedThenDiscretised) {
  // The plant is the unstable three-state model (c2d_unstable_zoh.csv) as a state_space block;
  // its linearisation is numerical, so K agrees with scipy's to the differentiation's accuracy.
  const std::string c2d = "c2d_unstable_zoh.csv", dare = "dare_unstable_zoh_cross.csv";
  auto compiled = compile_text("rigflow: 1\nname: dlqr_plant\nblocks:\n  plant: {type: state_space, A: " +
                               yaml_matrix(control_reference(c2d, 1)) + ", B: " + yaml_matrix(control_reference(c2d, 2)) +
                               ", C: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], D: [[0], [0], [0]]}\n"
                               "  controller: {type: dlqr, period: 0.2, plant: plant, x0: [0, 0, 0], u0: [0], "
                               "Q: " + yaml_matrix(control_reference(dare, 2)) + ", R: " + yaml_matrix(control_reference(dare, 3)) +
                               ", N: " + yaml_matrix(control_reference(dare, 4)) +
                               "}\nwires: [plant.out -> controller.x, controller.u -> plant.in]\n");
  const StateFeedbackDesign& design = state_feedback(compiled->diagram(), "controller");
  expect_matrix_near(design.A, control_reference(c2d, 5), 1e-8);
  expect_matrix_near(design.K, control_reference(dare, 6), 1e-7);
}

TEST(Dlqr, LoopAroundADoubleIntegratorFollowsTheDiscreteRecursion) {
  // The continuous plant x1' = x2, x2' = u sampled every h by the dlqr: between hits u is held,
  // so at the hits t_k = k h the plant state is exactly x[k+1] = (Ad - Bd K) x[k].
  // diagrams/dlqr_double_integrator.yaml: h = 0.1, Q = diag(1, 0.5), R = 0.2, x(0) = [1, -0.5].
  const double h = 0.1;
  auto compiled = compile_file(source_path("diagrams/dlqr_double_integrator.yaml"));
  const StateFeedbackDesign& design = state_feedback(compiled->diagram(), "controller");
  const Eigen::Matrix2d Ad = (Eigen::Matrix2d() << 1, h, 0, 1).finished();
  const Eigen::Vector2d Bd(h * h / 2, h);
  const Eigen::RowVector2d K = control_reference("dare_double_integrator_zoh.csv", 6);
  const ResultTable table = simulate(*compiled);
  const auto x1 = table.series("plant.out[0]"), x2 = table.series("plant.out[1]"), u = table.series("controller.u[0]");
  Eigen::Vector2d x(1, -0.5);
  int checked = 0;
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const double k = std::round(t / h);
    if (std::abs(t - k * h) > 1e-9) {
      // Between hits the output holds the last sample's command.
      EXPECT_NEAR(u[r], -(K * x)(0), 1e-7) << "t = " << t;
      continue;
    }
    if (r > 0) x = (Ad - Bd * K) * x;  // the state at this hit from the previous one
    EXPECT_NEAR(x1[r], x[0], 1e-7) << "t = " << t;
    EXPECT_NEAR(x2[r], x[1], 1e-7) << "t = " << t;
    ++checked;
  }
  EXPECT_EQ(checked, 61);
  EXPECT_NEAR(design.K(0, 0), K(0), 1e-10);
  // It settles: after 6 s the state is a small fraction of where it started.
  EXPECT_LT(std::hypot(x1.back(), x2.back()), 1e-3);
}

TEST(Dlqr, OutputIsTheOperatingPointMinusGainTimesDeviation) {
  StateFeedbackSettings s;
  s.K = Eigen::RowVector2d(2, -3);
  s.x0 = Eigen::Vector2d(1, 1);
  s.u0 = Eigen::VectorXd::Constant(1, 0.5);
  s.sample_period = 0.01;
  Dlqr dlqr(s);
  EXPECT_EQ(dlqr.sample_period(), 0.01);
  BlockEvaluator evaluator(dlqr);
  evaluator.set_input(0, Eigen::Vector2d(4, -1));
  EXPECT_DOUBLE_EQ(evaluator.output(0)[0], 0.5 - (2 * 3 + (-3) * (-2)));
}

std::string dlqr_error(const std::string& parameters) {
  return load_error("rigflow: 1\nname: bad\nblocks:\n  state: {type: constant, value: [0, 0]}\n  controller: {type: dlqr, " +
                    parameters + "}\nwires: [state.out -> controller.x]\n");
}

TEST(Dlqr, ReportsBadParametersAtTheBlock) {
  std::string error = dlqr_error("A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [1, 1], R: 1");
  EXPECT_NE(error.find("missing required parameter 'period'"), std::string::npos) << error;
  error = dlqr_error("period: -0.1, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [1, 1], R: 1");
  EXPECT_NE(error.find("test.yaml:5:36"), std::string::npos) << error;
  EXPECT_NE(error.find("'period' must be positive"), std::string::npos) << error;
  error = dlqr_error("period: 0.1, A: [[0, 1], [0, 0]], B: [[0], [1]], Ad: [[1, 0], [0, 1]], Bd: [[0], [1]], "
                     "Q: [1, 1], R: 1");
  EXPECT_NE(error.find("give either 'A' and 'B' or 'Ad' and 'Bd'"), std::string::npos) << error;
  error = dlqr_error("period: 0.1, Ad: [[1, 0], [0, 1]], Q: [1, 1], R: 1");
  EXPECT_NE(error.find("'Ad' and 'Bd' go together"), std::string::npos) << error;
  error = dlqr_error("period: 0.1, Ad: [[1, 0.1], [0, 1]], Bd: [[0], [1]], Q: [1, 1], R: 1, N: [[1, 2]]");
  EXPECT_NE(error.find("'N' must be 2x1"), std::string::npos) << error;
  error = dlqr_error("period: 0.1, Ad: [[1, 0.1], [0, 1]], Bd: [[0], [1]], Q: [1, 1], R: -1");
  EXPECT_NE(error.find("R is not positive definite"), std::string::npos) << error;
  EXPECT_NE(error.find("test.yaml:5:"), std::string::npos) << error;
  // x1 grows by 1.2 per sample and nothing reaches it.
  error = dlqr_error("period: 0.1, Ad: [[1.2, 0], [0, 0.5]], Bd: [[0], [1]], Q: [1, 1], R: 1");
  EXPECT_NE(error.find("(A, B) is not stabilisable"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigflow::testing
