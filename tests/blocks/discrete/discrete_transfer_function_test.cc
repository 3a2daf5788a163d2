// The discrete_transfer_function block against SciPy: lfilter for a filter given as num/den (with
// a0 != 1) and sosfilt for a 4th-order Butterworth low-pass in second-order sections, on one input
// sequence. The reference data and the sections come from
// tests/blocks/discrete/reference/discrete_transfer_function_reference.py.
#include "blocks/discrete/discrete_transfer_function.h"

#include <vector>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// The block's output at each sample of `u`.
std::vector<double> filter(const DiscreteTransferFunction& block, const std::vector<double>& u) {
  BlockEvaluator evaluator(block);
  std::vector<double> y;
  for (double value : u) {
    evaluator.set_input(0, vec({value}));
    y.push_back(evaluator.output(0)[0]);
    evaluator.update_discrete_state();
  }
  return y;
}

const std::string kReference = "tests/blocks/discrete/reference/discrete_transfer_function_reference.csv";

TEST(DiscreteTransferFunction, MatchesScipyLfilter) {
  const auto rows = read_reference_csv(kReference);
  ASSERT_EQ(rows.size(), 200u);
  std::vector<double> u;
  for (const auto& row : rows) u.push_back(row[1]);
  const DiscreteTransferFunction block(
      DiscreteTransferFunction::single_section(vec({0.4, 0.2, -0.1}), vec({2.0, -2.2, 1.0})), 0.01);
  const std::vector<double> y = filter(block, u);
  for (size_t k = 0; k < rows.size(); ++k) EXPECT_NEAR(y[k], rows[k][2], 1e-12) << "k = " << k;
}

TEST(DiscreteTransferFunction, SecondOrderSectionsMatchScipySosfilt) {
  const auto rows = read_reference_csv(kReference);
  const auto sos_rows = read_reference_csv("tests/blocks/discrete/reference/discrete_transfer_function_sos.csv");
  ASSERT_EQ(sos_rows.size(), 2u);
  Eigen::MatrixXd sos(2, 6);
  for (int s = 0; s < 2; ++s)
    for (int j = 0; j < 6; ++j) sos(s, j) = sos_rows[s][j];
  std::vector<double> u;
  for (const auto& row : rows) u.push_back(row[1]);
  const DiscreteTransferFunction block(sos, 0.01);
  const std::vector<double> y = filter(block, u);
  for (size_t k = 0; k < rows.size(); ++k) EXPECT_NEAR(y[k], rows[k][3], 1e-12) << "k = " << k;
}

TEST(DiscreteTransferFunction, AStrictlyProperFilterHasNoFeedthrough) {
  const DiscreteTransferFunction delay(DiscreteTransferFunction::single_section(vec({0.0, 1.0}), vec({1.0})), 0.1);
  EXPECT_FALSE(delay.has_direct_feedthrough(0, 0));
  EXPECT_EQ(filter(delay, {3.0, 4.0, 5.0}), (std::vector<double>{0.0, 3.0, 4.0}));  // z^-1
}

TEST(DiscreteTransferFunction, RefusesAZeroLeadingDenominator) {
  EXPECT_THROW(DiscreteTransferFunction(DiscreteTransferFunction::single_section(vec({1.0}), vec({0.0, 1.0})), 0.1),
               std::invalid_argument);
  EXPECT_NE(load_error("rigflow: 1\nname: f\nblocks:\n  f: {type: discrete_transfer_function, num: [1], den: [0, 1], "
                       "period: 0.1}\n")
                .find("a0 must not be 0"),
            std::string::npos);
}

}  // namespace
}  // namespace rigflow::testing
