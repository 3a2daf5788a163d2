// discrete_state_space: the difference equations step by step against closed-form solutions,
// the feedthrough claim, shape errors, a simulation held between hits, and evaluation without
// heap allocation.
#include "blocks/discrete/discrete_state_space.h"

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

TEST(DiscreteStateSpace, JordanBlockFreeResponseMatchesClosedForm) {
  // A = [l 1; 0 l] has A^k = [l^k, k l^(k-1); 0, l^k]; with u = 0, y[k] = C A^k x0.
  const double l = 0.8;
  DiscreteStateSpace block(matrix(2, 2, {l, 1, 0, l}), matrix(2, 1, {0, 1}), matrix(1, 2, {1, 0}), Eigen::MatrixXd(),
                           Eigen::Vector2d(2.0, 3.0), 0.1);
  EXPECT_FALSE(block.has_direct_feedthrough(0, 0));
  EXPECT_EQ(block.num_model_states(), 2);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Zero(1));
  for (int k = 0; k < 20; ++k) {
    const double expected = 2.0 * std::pow(l, k) + 3.0 * k * std::pow(l, k - 1);
    EXPECT_NEAR(evaluator.output(0)[0], expected, 1e-12) << "k = " << k;
    evaluator.update_discrete_state();
  }
}

TEST(DiscreteStateSpace, ForcedScalarResponseMatchesGeometricSeries) {
  // x[k+1] = a x + b u, y = c x + d u with constant u:
  //   x[k] = a^k x0 + b u (1 - a^k)/(1 - a),  y[k] = c x[k] + d u.
  const double a = 0.5, b = 2.0, c = 3.0, d = 0.25, x0 = 1.0, u = 4.0;
  DiscreteStateSpace block(matrix(1, 1, {a}), matrix(1, 1, {b}), matrix(1, 1, {c}), matrix(1, 1, {d}),
                           Eigen::VectorXd::Constant(1, x0), 0.2, 0.1);
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
  EXPECT_EQ(block.sample_period(), 0.2);
  EXPECT_EQ(block.sample_offset(), 0.1);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, u));
  for (int k = 0; k < 30; ++k) {
    const double x = std::pow(a, k) * x0 + b * u * (1 - std::pow(a, k)) / (1 - a);
    EXPECT_NEAR(evaluator.output(0)[0], c * x + d * u, 1e-12) << "k = " << k;
    EXPECT_NEAR(evaluator.discrete_state()[0], x, 1e-12);
    evaluator.update_discrete_state();
  }
}

TEST(DiscreteStateSpace, ShapeErrorsNameTheMatrices) {
  EXPECT_THROW(DiscreteStateSpace(matrix(1, 1, {1}), matrix(1, 1, {1}), matrix(1, 1, {1}), Eigen::MatrixXd(),
                                  Eigen::VectorXd(), 0.0),
               std::invalid_argument);
  const std::string error = load_error(R"(rigflow: 1
name: bad
blocks:
  u: {type: constant, value: 1}
  controller: {type: discrete_state_space, A: [[1]], B: [[1]], C: [[1]], D: [[1, 2]], period: 0.1}
wires:
  - u.out -> controller.in
)");
  EXPECT_NE(error.find("test.yaml:5:"), std::string::npos) << error;
  EXPECT_NE(error.find("block 'controller': 'D' is 1x2 but 'C' is 1x1 and 'B' is 1x1"), std::string::npos) << error;
}

TEST(DiscreteStateSpace, AccumulatorIsHeldBetweenHits) {
  // x[k+1] = x[k] + 0.5 u, y = x: with u = 1 the output at hit k (t_k = 0.2 k) is 0.5 k.
  ResultTable table = simulate_text(R"(rigflow: 1
name: accumulator
blocks:
  u: {type: constant, value: 1}
  sum: {type: discrete_state_space, A: [[1]], B: [[0.5]], C: [[1]], period: 0.2}
wires:
  - u.out -> sum.in
log: [sum.out]
simulation:
  t_end: 2
  dt_out: 0.05
)");
  ASSERT_EQ(table.rows(), 41);
  const auto y = table.series("sum.out[0]");
  for (int r = 0; r < table.rows(); ++r)
    EXPECT_EQ(y[r], 0.5 * (r / 4)) << "t = " << table.times()[r];  // t = 0.05 r, hits every 4 rows
}

TEST(DiscreteStateSpace, EvaluationDoesNotAllocate) {
  if (!malloc_counting_works) GTEST_SKIP() << "malloc is not countable under AddressSanitizer";
  EXPECT_GT(mallocs_during([] {
              Eigen::VectorXd v = Eigen::VectorXd::Ones(64);
              EXPECT_EQ(v.sum(), 64.0);
            }),
            0);
  DiscreteStateSpace block(Eigen::MatrixXd::Identity(6, 6) * 0.5, Eigen::MatrixXd::Ones(6, 3),
                           Eigen::MatrixXd::Ones(4, 6), Eigen::MatrixXd::Ones(4, 3), Eigen::VectorXd::Ones(6), 0.1);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::Vector3d(1, 2, 3));
  const Context context = evaluator.context();
  EXPECT_EQ(mallocs_during([&] {
              block.calc_outputs(context);
              block.update_discrete_state(context);
            }),
            0);
  // x[1] = 0.5 * 1 + (1 + 2 + 3) = 6.5 in every element: the update really ran.
  EXPECT_EQ(evaluator.discrete_state().head(6), Eigen::VectorXd::Constant(6, 6.5));
}

}  // namespace
}  // namespace rigflow::testing
