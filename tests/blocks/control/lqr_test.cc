// The lqr block: gains designed from the trimmed, linearised tlip and from the paper's printed
// matrices against papers.md, the control law against a hand computation, and errors.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "blocks/control/lqr.h"
#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

const StateFeedbackDesign& lqr_block(const CompiledDiagram& compiled, const std::string& name) {
  return state_feedback(compiled.diagram(), name);
}

TEST(Lqr, GainFromTheExactLinearisationOfTheTrimmedPlant) {
  auto compiled = compile_file(source_path("diagrams/tlip_momentum.yaml"));
  const StateFeedbackDesign& lqr = lqr_block(*compiled, "controller");
  ASSERT_EQ(lqr.K.rows(), 1);
  ASSERT_EQ(lqr.K.cols(), 4);
  // papers.md: exact linearisation gives [-555.5, -95.5, -217.0, -44.2] (printed to 0.1)
  const double expected[] = {-555.5, -95.5, -217.0, -44.2};
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(lqr.K(0, j), expected[j], 0.05 + 1e-9) << "k" << j + 1;
  EXPECT_NEAR(lqr.x0[0], 0.135607, 5e-7);
  EXPECT_NEAR(lqr.x0[2], -20 * 3.14159265358979323846 / 180, 1e-12);
  EXPECT_NEAR(lqr.u0[0], 0.4015, 5e-5);
  // The closed loop of the design is stable.
  const Eigen::MatrixXd closed = lqr.A - lqr.B * lqr.K;
  EXPECT_LT(closed.eigenvalues().real().maxCoeff(), 0);
}

TEST(Lqr, GainFromThePrintedMatrices) {
  auto compiled = compile_text(R"(
rigflow: 1
name: printed
blocks:
  state: {type: constant, value: [0, 0, 0, 0]}
  controller:
    type: lqr
    A: [[0, 1, 0, 0], [37.70, 0, 3.36, 29.4], [0, 0, 0, 1], [-8.37, 0, 20.64, -62.71]]
    B: [[0], [-9.86], [0], [21.0]]
    Q: [10, 0.1, 10, 0.1]
    R: 1
wires:
  - state.out -> controller.x
)");
  const StateFeedbackDesign& lqr = lqr_block(*compiled, "controller");
  const double expected[] = {-510.2, -87.7, -199.6, -40.5};  // papers.md (checked there)
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(lqr.K(0, j), expected[j], 0.05 + 1e-9) << "k" << j + 1;
}

TEST(Lqr, OutputIsTheOperatingPointMinusGainTimesDeviation) {
  LqrSettings s;
  s.A = Eigen::MatrixXd::Zero(2, 2);
  s.B = Eigen::MatrixXd::Zero(2, 1);
  s.K = Eigen::MatrixXd(1, 2);
  s.K << 2, -3;
  s.x0 = Eigen::Vector2d(1, 1);
  s.u0 = Eigen::VectorXd::Constant(1, 0.5);
  Lqr lqr(s);
  EXPECT_TRUE(lqr.has_direct_feedthrough(0, 0));
  BlockEvaluator evaluator(lqr);
  evaluator.set_input(0, Eigen::Vector2d(4, -1));
  // 0.5 - (2 * 3 + (-3) * (-2)) = -11.5
  EXPECT_DOUBLE_EQ(evaluator.output(0)[0], -11.5);
}

TEST(Lqr, ReportsAMissingPlantAndBadSizes) {
  std::string error = load_error(R"(
rigflow: 1
name: bad
blocks:
  state: {type: constant, value: [0, 0, 0, 0]}
  controller: {type: lqr, plant: nothing, Q: [1, 1, 1, 1], R: 1}
wires:
  - state.out -> controller.x
)");
  EXPECT_NE(error.find("no block named 'nothing'"), std::string::npos) << error;
  EXPECT_NE(error.find("test.yaml:6:"), std::string::npos) << error;
  error = load_error(R"(
rigflow: 1
name: bad
blocks:
  state: {type: constant, value: [0, 0]}
  controller: {type: lqr, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [1, 1, 1], R: 1}
wires:
  - state.out -> controller.x
)");
  EXPECT_NE(error.find("'Q' must be 2x2"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigflow::testing
