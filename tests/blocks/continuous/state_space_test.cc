// state_space: outputs and derivatives on known inputs, the feedthrough claim, shape errors,
// a step response against the analytic solution, and evaluation without heap allocation.
#include "blocks/continuous/state_space.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/blocks/malloc_counter.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

Eigen::MatrixXd matrix(int rows, int cols, std::initializer_list<double> values) {
  Eigen::MatrixXd m(rows, cols);
  auto it = values.begin();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = *it++;
  return m;
}

TEST(StateSpace, DerivativesAndOutputsOnKnownInputs) {
  // x'' + 3x' + 2x = u as a 2-state system; worked by hand at x = (1, 2), u = 0.5.
  StateSpace block(matrix(2, 2, {0, 1, -2, -3}), matrix(2, 1, {0, 1}), matrix(1, 2, {1, 0}));
  BlockEvaluator evaluator(block);
  evaluator.set_state(Eigen::Vector2d(1.0, 2.0));
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 0.5));
  const Eigen::VectorXd dx = evaluator.derivatives();
  EXPECT_DOUBLE_EQ(dx[0], 2.0);               // x2
  EXPECT_DOUBLE_EQ(dx[1], -2.0 - 6.0 + 0.5);  // -2 x1 - 3 x2 + u
  EXPECT_DOUBLE_EQ(evaluator.output(0)[0], 1.0);
}

TEST(StateSpace, MultipleInputsAndOutputsWithFeedthrough) {
  // 1 state, 2 inputs, 2 outputs: y = (2x + u1, -x + 3 u2).
  StateSpace block(matrix(1, 1, {-1}), matrix(1, 2, {1, -1}), matrix(2, 1, {2, -1}), matrix(2, 2, {1, 0, 0, 3}),
                   Eigen::VectorXd::Constant(1, 4.0));
  ASSERT_EQ(block.inputs()[0].width, 2);
  ASSERT_EQ(block.outputs()[0].width, 2);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::Vector2d(10.0, 20.0));
  const Eigen::VectorXd y = evaluator.output(0);
  EXPECT_DOUBLE_EQ(y[0], 2 * 4.0 + 10.0);
  EXPECT_DOUBLE_EQ(y[1], -4.0 + 60.0);
  EXPECT_DOUBLE_EQ(evaluator.derivatives()[0], -4.0 + 10.0 - 20.0);
}

TEST(StateSpace, FeedthroughOnlyWhenDIsNonzero) {
  StateSpace without(matrix(1, 1, {-1}), matrix(1, 1, {1}), matrix(1, 1, {1}));
  EXPECT_FALSE(without.has_direct_feedthrough(0, 0));
  StateSpace zero_d(matrix(1, 1, {-1}), matrix(1, 1, {1}), matrix(1, 1, {1}), matrix(1, 1, {0}));
  EXPECT_FALSE(zero_d.has_direct_feedthrough(0, 0));
  StateSpace with(matrix(1, 1, {-1}), matrix(1, 1, {1}), matrix(1, 1, {1}), matrix(1, 1, {0.5}));
  EXPECT_TRUE(with.has_direct_feedthrough(0, 0));
  // Without feedthrough the output must not read the input: an input of NaN cannot reach it.
  BlockEvaluator evaluator(without);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, std::nan("")));
  EXPECT_FALSE(std::isnan(evaluator.output(0)[0]));
}

TEST(StateSpace, ShapeErrorsNameTheMismatchedMatrices) {
  auto message = [](auto&& make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const Eigen::MatrixXd a = matrix(2, 2, {0, 1, -2, -3});
  EXPECT_NE(message([] { StateSpace(matrix(2, 3, {0, 0, 0, 0, 0, 0}), matrix(2, 1, {0, 1}), matrix(1, 2, {1, 0})); })
                .find("'A' must be square"),
            std::string::npos);
  EXPECT_NE(message([&] { StateSpace(a, matrix(3, 1, {0, 1, 2}), matrix(1, 2, {1, 0})); })
                .find("'B' is 3x1 but 'A' is 2x2"),
            std::string::npos);
  EXPECT_NE(message([&] { StateSpace(a, matrix(2, 1, {0, 1}), matrix(1, 3, {1, 0, 0})); })
                .find("'C' is 1x3 but 'A' is 2x2"),
            std::string::npos);
  EXPECT_NE(message([&] { StateSpace(a, matrix(2, 1, {0, 1}), matrix(1, 2, {1, 0}), matrix(1, 2, {1, 1})); })
                .find("'D' is 1x2 but 'C' is 1x2 and 'B' is 2x1"),
            std::string::npos);
  EXPECT_NE(message([&] {
              StateSpace(a, matrix(2, 1, {0, 1}), matrix(1, 2, {1, 0}), Eigen::MatrixXd(), Eigen::VectorXd::Zero(3));
            }).find("'x0' has 3 values but 'A' is 2x2"),
            std::string::npos);
}

TEST(StateSpace, ShapeErrorInYamlIsPlacedAtTheBlock) {
  const std::string error = load_error(R"(rigflow: 1
name: bad
blocks:
  u: {type: constant, value: 1}
  plant: {type: state_space, A: [[0, 1], [-2, -3]], B: [[0], [1], [2]], C: [[1, 0]]}
wires:
  - u.out -> plant.in
)");
  EXPECT_NE(error.find("test.yaml:5:"), std::string::npos) << error;
  EXPECT_NE(error.find("block 'plant': 'B' is 3x1 but 'A' is 2x2"), std::string::npos) << error;
}

TEST(StateSpace, StepResponseOfSecondOrderSystemMatchesAnalyticSolution) {
  // x'' + 3x' + 2x = 2u, u = 1 from t = 0, x(0) = x'(0) = 0: poles -1 and -2, so
  // x(t) = 1 - 2 e^-t + e^-2t (check: x(0) = 0, x'(0) = 2 - 2 = 0, x(inf) = 1).
  ResultTable table = simulate_text(R"(rigflow: 1
name: second_order
blocks:
  u: {type: constant, value: 1}
  plant: {type: state_space, A: [[0, 1], [-2, -3]], B: [[0], [2]], C: [[1, 0], [0, 1]]}
wires:
  - u.out -> plant.in
log: [plant.out]
simulation:
  t_end: 4
  dt_out: 0.05
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  ASSERT_EQ(table.rows(), 81);
  const auto x = table.series("plant.out[0]"), v = table.series("plant.out[1]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(x[r], 1 - 2 * std::exp(-t) + std::exp(-2 * t), 1e-7) << "t = " << t;
    EXPECT_NEAR(v[r], 2 * std::exp(-t) - 2 * std::exp(-2 * t), 1e-7) << "t = " << t;
  }
}

TEST(StateSpace, EvaluationDoesNotAllocate) {
  if (!malloc_counting_works) GTEST_SKIP() << "malloc is not countable under AddressSanitizer";
  // The counter itself must see Eigen's heap use, or this test could not fail.
  EXPECT_GT(mallocs_during([] {
              Eigen::VectorXd v = Eigen::VectorXd::Ones(64);
              EXPECT_EQ(v.sum(), 64.0);
            }),
            0);
  StateSpace block(Eigen::MatrixXd::Identity(6, 6) * -1.0, Eigen::MatrixXd::Ones(6, 3), Eigen::MatrixXd::Ones(4, 6),
                   Eigen::MatrixXd::Ones(4, 3));
  BlockEvaluator evaluator(block);
  const Context context = evaluator.context();
  EXPECT_EQ(mallocs_during([&] {
              block.calc_outputs(context);
              block.calc_derivatives(context);
            }),
            0);
}

}  // namespace
}  // namespace rigflow::testing
