// transfer_function: the controllable canonical realisation, normalisation, the feedthrough
// claim, errors, the frequency response against direct polynomial evaluation, and step
// responses against the analytic solutions.
#include "blocks/continuous/transfer_function.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

Eigen::VectorXd coefficients(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double value : values) v[i++] = value;
  return v;
}

std::string error_of(const Eigen::VectorXd& num, const Eigen::VectorXd& den) {
  try {
    TransferFunction block(num, den);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TransferFunction, ControllableCanonicalFormOfAStrictlyProperSystem) {
  // G = (2s + 3) / (s^2 + 4s + 5), written by hand in controllable canonical form.
  const StateSpaceMatrices m = controllable_canonical_form(coefficients({2, 3}), coefficients({1, 4, 5}));
  Eigen::Matrix2d a;
  a << -4, -5, 1, 0;
  EXPECT_EQ(m.a, Eigen::MatrixXd(a));
  EXPECT_EQ(m.b, Eigen::MatrixXd(Eigen::Vector2d(1, 0)));
  EXPECT_EQ(m.c, Eigen::MatrixXd(Eigen::RowVector2d(2, 3)));
  EXPECT_EQ(m.d(0, 0), 0.0);
  TransferFunction block(coefficients({2, 3}), coefficients({1, 4, 5}));
  EXPECT_EQ(block.type_name(), "transfer_function");
  EXPECT_EQ(block.num_states(), 2);
  EXPECT_FALSE(block.has_direct_feedthrough(0, 0));
}

TEST(TransferFunction, NormalisedByTheLeadingDenominatorCoefficient) {
  const StateSpaceMatrices scaled = controllable_canonical_form(coefficients({4, 6}), coefficients({2, 8, 10}));
  const StateSpaceMatrices plain = controllable_canonical_form(coefficients({2, 3}), coefficients({1, 4, 5}));
  EXPECT_EQ(scaled.a, plain.a);
  EXPECT_EQ(scaled.b, plain.b);
  EXPECT_EQ(scaled.c, plain.c);
  EXPECT_EQ(scaled.d, plain.d);
}

TEST(TransferFunction, BiproperSystemFeedsThrough) {
  // (s + 3)/(s + 1) = 1 + 2/(s + 1): D = 1, C = 2, A = -1.
  TransferFunction block(coefficients({1, 3}), coefficients({1, 1}));
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
  EXPECT_EQ(block.a()(0, 0), -1.0);
  EXPECT_EQ(block.c()(0, 0), 2.0);
  EXPECT_EQ(block.d()(0, 0), 1.0);
  BlockEvaluator evaluator(block);
  evaluator.set_state(Eigen::VectorXd::Constant(1, 0.5));
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_DOUBLE_EQ(evaluator.output(0)[0], 2 * 0.5 + 3.0);
  EXPECT_DOUBLE_EQ(evaluator.derivatives()[0], -0.5 + 3.0);
}

TEST(TransferFunction, LeadingZerosOfTheNumeratorAreDropped) {
  TransferFunction block(coefficients({0, 0, 1}), coefficients({1, 1}));
  EXPECT_FALSE(block.has_direct_feedthrough(0, 0));
  EXPECT_EQ(block.num_states(), 1);
}

TEST(TransferFunction, PureGainHasNoStateAndFeedsThrough) {
  TransferFunction block(coefficients({3}), coefficients({2}));
  EXPECT_EQ(block.num_states(), 0);
  EXPECT_TRUE(block.has_direct_feedthrough(0, 0));
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, 4.0));
  EXPECT_DOUBLE_EQ(evaluator.output(0)[0], 6.0);
}

TEST(TransferFunction, RejectsImproperAndZeroLeadingDenominator) {
  EXPECT_NE(error_of(coefficients({1, 0, 0}), coefficients({1, 1})).find("improper"), std::string::npos);
  EXPECT_NE(error_of(coefficients({1}), coefficients({0, 1})).find("leading coefficient of 'den' is zero"),
            std::string::npos);
  EXPECT_NE(error_of(coefficients({1}), Eigen::VectorXd()).find("'den'"), std::string::npos);
  const std::string error = load_error(R"(rigflow: 1
name: bad
blocks:
  u: {type: constant, value: 1}
  g: {type: transfer_function, num: [1, 2, 3], den: [1, 1]}
wires:
  - u.out -> g.in
)");
  EXPECT_NE(error.find("test.yaml:5:"), std::string::npos) << error;
  EXPECT_NE(error.find("block 'g': improper transfer function"), std::string::npos) << error;
}

TEST(TransferFunction, FrequencyResponseMatchesThePolynomials) {
  // G = (0.5 s^3 - s^2 + 2s + 7) / (2 s^3 + 3 s^2 + 5 s + 1): C (jwI - A)^-1 B + D must equal
  // num(jw)/den(jw) evaluated directly (Horner), at several frequencies.
  const Eigen::VectorXd num = coefficients({0.5, -1, 2, 7}), den = coefficients({2, 3, 5, 1});
  const StateSpaceMatrices m = controllable_canonical_form(num, den);
  auto polynomial = [](const Eigen::VectorXd& p, std::complex<double> s) {
    std::complex<double> value = 0.0;
    for (Eigen::Index i = 0; i < p.size(); ++i) value = value * s + p[i];
    return value;
  };
  for (double w : {0.0, 0.1, 1.0, 3.0, 30.0}) {
    const std::complex<double> s(0.0, w);
    const Eigen::MatrixXcd resolvent = s * Eigen::MatrixXcd::Identity(3, 3) - m.a.cast<std::complex<double>>();
    const std::complex<double> realised =
        (m.c.cast<std::complex<double>>() * resolvent.partialPivLu().solve(m.b.cast<std::complex<double>>()))(0, 0) +
        m.d(0, 0);
    const std::complex<double> direct = polynomial(num, s) / polynomial(den, s);
    EXPECT_NEAR(std::abs(realised - direct), 0.0, 1e-12 * std::abs(direct)) << "w = " << w;
  }
}

TEST(TransferFunction, StepResponsesMatchAnalyticSolutions) {
  // lag = 1/(0.5 s + 1): y = 1 - e^(-2t).
  // lead = (s + 3)/(s^2 + 3s + 2): Y = (s+3)/(s (s+1)(s+2)), partial fractions give
  //   y = 3/2 - 2 e^-t + 1/2 e^-2t.
  ResultTable table = simulate_text(R"(rigflow: 1
name: tf_steps
blocks:
  u: {type: constant, value: 1}
  lag: {type: transfer_function, num: [1], den: [0.5, 1]}
  lead: {type: transfer_function, num: [1, 3], den: [1, 3, 2]}
wires:
  - u.out -> lag.in
  - u.out -> lead.in
log: [lag.out, lead.out]
simulation:
  t_end: 5
  dt_out: 0.05
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  ASSERT_EQ(table.rows(), 101);
  const auto lag = table.series("lag.out[0]"), lead = table.series("lead.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(lag[r], 1 - std::exp(-2 * t), 1e-7) << "t = " << t;
    EXPECT_NEAR(lead[r], 1.5 - 2 * std::exp(-t) + 0.5 * std::exp(-2 * t), 1e-7) << "t = " << t;
  }
}

}  // namespace
}  // namespace rigflow::testing
