// Poles, damping, transmission zeros and the stability verdict (framework/control/poles_zeros.h)
// against models whose answers are written by hand in the comments.
#include "framework/control/poles_zeros.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rigflow::control {
namespace poles_zeros_test {

Eigen::MatrixXd matrix_of(int rows, int cols, std::initializer_list<double> values) {
  Eigen::MatrixXd m(rows, cols);
  auto it = values.begin();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = *it++;
  return m;
}

// s^2 + 2 s + 4 = 0: wn = 2, zeta = 1/2, poles -1 +- sqrt(3) i, time constant 1 / 1; and a real
// pole -10 (zeta 1, wn 10, tau 0.1).
TEST(PolesZeros, DampingNaturalFrequencyAndTimeConstantOfAStableModel) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3);
  A.topLeftCorner(2, 2) = matrix_of(2, 2, {0, 1, -4, -2});
  A(2, 2) = -10;
  const PoleReport r = describe_poles(A);
  ASSERT_EQ(r.poles.size(), 3u);
  EXPECT_NEAR(r.poles[0].pole.real(), -1, 1e-12);
  EXPECT_NEAR(r.poles[0].pole.imag(), std::sqrt(3.0), 1e-12);  // the pair, positive part first
  EXPECT_NEAR(r.poles[1].pole.imag(), -std::sqrt(3.0), 1e-12);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(r.poles[i].natural_frequency, 2, 1e-12);
    EXPECT_NEAR(r.poles[i].damping, 0.5, 1e-12);
    EXPECT_NEAR(r.poles[i].time_constant, 1, 1e-12);
  }
  EXPECT_NEAR(r.poles[2].natural_frequency, 10, 1e-12);
  EXPECT_NEAR(r.poles[2].damping, 1, 1e-12);
  EXPECT_NEAR(r.poles[2].time_constant, 0.1, 1e-12);
  EXPECT_EQ(r.stability, Stability::kStable);
  EXPECT_EQ(r.verdict, "stable: every pole in the left half-plane");
}

// s^2 - 0.2 s + 4.01 = 0: poles 0.1 +- 2i, a growing pair named once in the verdict; damping
// -0.1/sqrt(4.01), time constant -1/0.1.
TEST(PolesZeros, AnUnstablePairIsNamedOnce) {
  const PoleReport r = describe_poles(matrix_of(2, 2, {0, 1, -4.01, 0.2}));
  EXPECT_EQ(r.stability, Stability::kUnstable);
  EXPECT_EQ(r.verdict, "unstable: 2 poles in the right half-plane (+0.1 ± 2i)");
  ASSERT_EQ(r.unstable_poles.size(), 2u);
  EXPECT_NEAR(r.poles[0].damping, -0.1 / std::sqrt(4.01), 1e-12);
  EXPECT_NEAR(r.poles[0].time_constant, -10, 1e-10);
  const PoleReport one = describe_poles(matrix_of(2, 2, {1, 0, 0, -2}));
  EXPECT_EQ(one.verdict, "unstable: 1 pole in the right half-plane (+1)");
}

// An oscillator (+-2i) and two separate integrators are marginal; a double integrator (a Jordan
// block at 0, x = x0 + v0 t) grows and is unstable.
TEST(PolesZeros, BoundaryPolesAreMarginalUnlessRepeatedWithoutEigenvectors) {
  const PoleReport oscillator = describe_poles(matrix_of(2, 2, {0, 1, -4, 0}));
  EXPECT_EQ(oscillator.stability, Stability::kMarginal);
  EXPECT_EQ(oscillator.verdict, "marginal: 2 poles on the imaginary axis (+0 ± 2i), none in the right half-plane");
  EXPECT_EQ(describe_poles(Eigen::MatrixXd::Zero(2, 2)).stability, Stability::kMarginal);
  const PoleReport integrators = describe_poles(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_TRUE(std::isnan(integrators.poles[0].damping));
  EXPECT_TRUE(std::isinf(integrators.poles[0].time_constant));
  const PoleReport doubled = describe_poles(matrix_of(2, 2, {0, 1, 0, 0}));
  EXPECT_EQ(doubled.stability, Stability::kUnstable);
  EXPECT_NE(doubled.verdict.find("a repeated pole on the imaginary axis without as many eigenvectors"),
            std::string::npos)
      << doubled.verdict;
}

// Discrete, T = 0.1 s: z = 0.5 samples s = ln(0.5)/0.1 (zeta 1, tau = 0.1/ln 2); z = 1.2 is
// outside the unit circle; z = 0.9 e^(+-i pi/4) samples s = (ln 0.9 +- i pi/4)/0.1.
TEST(PolesZeros, DiscretePolesAreJudgedAgainstTheUnitCircle) {
  const double T = 0.1, r = 0.9, theta = M_PI / 4;
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(3, 3);
  Ad(0, 0) = 0.5;
  Ad.bottomRightCorner(2, 2) =
      matrix_of(2, 2, {r * std::cos(theta), -r * std::sin(theta), r * std::sin(theta), r * std::cos(theta)});
  const PoleReport stable = describe_poles(Ad, T);
  EXPECT_EQ(stable.verdict, "stable: every pole inside the unit circle");
  const PoleDescription* half = nullptr;
  const PoleDescription* pair = nullptr;
  for (const auto& p : stable.poles) {
    if (std::abs(p.pole - 0.5) < 1e-12) half = &p;
    if (p.pole.imag() > 0) pair = &p;
  }
  ASSERT_TRUE(half && pair);
  EXPECT_NEAR(half->natural_frequency, std::log(2.0) / T, 1e-10);
  EXPECT_NEAR(half->damping, 1, 1e-12);
  EXPECT_NEAR(half->time_constant, T / std::log(2.0), 1e-12);
  EXPECT_NEAR(half->magnitude, 0.5, 1e-12);
  const std::complex<double> s(std::log(r) / T, theta / T);
  EXPECT_NEAR(pair->natural_frequency, std::abs(s), 1e-9);
  EXPECT_NEAR(pair->damping, -s.real() / std::abs(s), 1e-12);
  EXPECT_NEAR(pair->magnitude, r, 1e-12);
  Ad(0, 0) = 1.2;
  const PoleReport unstable = describe_poles(Ad, T);
  EXPECT_EQ(unstable.verdict, "unstable: 1 pole outside the unit circle (+1.2)");
}

// (s + 3) / ((s + 1)(s + 2)) in controllable canonical form: one zero, -3. Block-diagonal with
// (s - 1)/(s + 4) = 1 - 5/(s + 4): a square 2 x 2 model whose zeros are -3 and +1.
TEST(PolesZeros, TransmissionZerosOfSquareModels) {
  const Eigen::MatrixXd A = matrix_of(2, 2, {0, 1, -2, -3}), B = matrix_of(2, 1, {0, 1}), C = matrix_of(1, 2, {3, 1});
  const auto siso = transmission_zeros(A, B, C, Eigen::MatrixXd::Zero(1, 1));
  ASSERT_EQ(siso.size(), 1u);
  EXPECT_NEAR(siso[0].real(), -3, 1e-10);
  Eigen::MatrixXd A2 = Eigen::MatrixXd::Zero(3, 3), B2 = Eigen::MatrixXd::Zero(3, 2), C2 = Eigen::MatrixXd::Zero(2, 3);
  A2.topLeftCorner(2, 2) = A;
  A2(2, 2) = -4;
  B2.block(0, 0, 2, 1) = B;
  B2(2, 1) = 1;
  C2.block(0, 0, 1, 2) = C;
  C2(1, 2) = -5;
  const Eigen::MatrixXd D2 = matrix_of(2, 2, {0, 0, 0, 1});
  const auto mimo = transmission_zeros(A2, B2, C2, D2);
  ASSERT_EQ(mimo.size(), 2u);
  EXPECT_NEAR(mimo[0].real(), 1, 1e-10);
  EXPECT_NEAR(mimo[1].real(), -3, 1e-10);
  EXPECT_THROW(transmission_zeros(A2, B2, C2.topRows(1), D2.topRows(1)), std::invalid_argument);
}

// With D invertible every zero is finite: the eigenvalues of A - B D^-1 C (the poles of the
// inverse model), a second way to the same numbers.
TEST(PolesZeros, ZerosWithAnInvertibleFeedthroughAreThePolesOfTheInverse) {
  const Eigen::MatrixXd A = matrix_of(3, 3, {-1, 2, 0, 0, -3, 1, 1, 0, -5});
  const Eigen::MatrixXd B = matrix_of(3, 1, {1, 0.5, -1}), C = matrix_of(1, 3, {0.3, -2, 1});
  const Eigen::MatrixXd D = matrix_of(1, 1, {2});
  const auto zeros = transmission_zeros(A, B, C, D);
  const Eigen::VectorXcd inverse_poles = (A - B * C / 2.0).eigenvalues();
  ASSERT_EQ(zeros.size(), 3u);
  for (const auto& z : zeros) {
    double nearest = INFINITY;
    for (Eigen::Index i = 0; i < 3; ++i) nearest = std::min(nearest, std::abs(z - inverse_poles[i]));
    EXPECT_LT(nearest, 1e-10) << z;
  }
}

TEST(PolesZeros, PoleText) {
  EXPECT_EQ(pole_text({-2.53, 0}), "-2.53");
  EXPECT_EQ(pole_text({0.0233, 4.12}), "+0.0233 ± 4.12i");
  EXPECT_EQ(pole_text({1e-20, -3}), "+0 ± 3i");
}

}  // namespace poles_zeros_test
}  // namespace rigflow::control
