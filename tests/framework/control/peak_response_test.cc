// Peak coefficients of exp(Acl t) against a closed form and the values of paper 000.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "framework/control/peak_response.h"

namespace rigflow::control {
namespace {

// Critically damped: exp(A t) = e^-t [[1 + t, t], [-t, 1 - t]] for A = [[0, 1], [-1, -2]].
TEST(PeakCoefficients, CriticallyDampedClosedForm) {
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -1, -2;
  const PeakCoefficients top = peak_coefficients(A, 0);
  EXPECT_NEAR(top.coefficients[0], 1.0, 1e-12);  // (1 + t) e^-t, largest at t = 0
  EXPECT_NEAR(top.times[0], 0.0, 1e-6);
  EXPECT_NEAR(top.coefficients[1], std::exp(-1.0), 1e-12);  // t e^-t, largest at t = 1
  EXPECT_NEAR(top.times[1], 1.0, 1e-5);
  const PeakCoefficients bottom = peak_coefficients(A, 1);
  EXPECT_NEAR(bottom.coefficients[0], std::exp(-1.0), 1e-12);
  EXPECT_NEAR(bottom.coefficients[1], 1.0, 1e-12);  // |1 - t| e^-t: 1 at t = 0 beats e^-2 at t = 2
}

TEST(PeakCoefficients, PaperSwitchingCoefficients) {
  // Paper 000: printed A, B and printed K, u = -K x; the theta1' row (index 1).
  Eigen::MatrixXd A(4, 4), B(4, 1), K(1, 4);
  A << 0, 1, 0, 0, 37.70, 0, 3.36, 29.4, 0, 0, 0, 1, -8.37, 0, 20.64, -62.71;
  B << 0, -9.86, 0, 21.0;
  K << -556.3, -95.7, -217.3, -44.3;
  const Eigen::MatrixXd closed = A - B * K;
  const PeakCoefficients peaks = peak_coefficients(closed, 1);
  std::cout << "peak coefficients " << peaks.coefficients.transpose() << " at t = " << peaks.times.transpose() << "\n";
  const double printed[4] = {63.46, 10.12, 24.87, 4.72};  // papers.md ("checked")
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(peaks.coefficients[j], printed[j], 0.005) << j;  // printed rounded to 0.01
    // The value really is |F(t_j)_(1, j)| and no direct sample on a dense grid exceeds it.
    auto entry = [&](double t) {
      const Eigen::MatrixXd transition = (closed * t).exp();
      return std::abs(transition(1, j));
    };
    EXPECT_NEAR(entry(peaks.times[j]), peaks.coefficients[j], 1e-12 * printed[j]);
    double sampled = 0;
    for (double t = 0; t < 10; t += 1e-3) sampled = std::max(sampled, entry(t));
    EXPECT_LE(sampled, peaks.coefficients[j] * (1 + 1e-12));
  }
}

TEST(PeakCoefficients, RejectsUnstableOrBadInput) {
  EXPECT_THROW(peak_coefficients(Eigen::MatrixXd::Identity(2, 2), 0), std::invalid_argument);
  EXPECT_THROW(peak_coefficients(-Eigen::MatrixXd::Identity(2, 2), 2), std::invalid_argument);
  EXPECT_THROW(peak_coefficients(Eigen::MatrixXd::Zero(2, 3), 0), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::control
