// The saturation describing function, its inverse, and the loop gain margin of paper 000.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "framework/control/describing_function.h"

namespace rigflow::control {
namespace {

// The first Fourier sine coefficient of sat(A sin t) divided by A, by the midpoint rule over a
// period (spectrally accurate for a periodic integrand): an independent reference for alpha(A).
double fourier_gain(double amplitude, double level) {
  const int points = 200000;
  double sum = 0;
  for (int k = 0; k < points; ++k) {
    const double t = 2 * std::numbers::pi * (k + 0.5) / points;
    const double input = amplitude * std::sin(t);
    sum += std::clamp(input, -level, level) * std::sin(t);
  }
  return sum * (2 * std::numbers::pi / points) / (std::numbers::pi * amplitude);
}

TEST(DescribingFunction, MatchesTheFourierCoefficientOfTheSaturatedSine) {
  for (double amplitude : {0.5, 1.0, 1.001, 1.2, 2.0, 5.0, 40.0})
    EXPECT_NEAR(saturation_describing_function(amplitude, 1.0), fourier_gain(amplitude, 1.0), 1e-6) << amplitude;
  EXPECT_EQ(saturation_describing_function(0.0, 1.0), 1.0);
  EXPECT_NEAR(saturation_describing_function(1e6, 1.0), 4.0 / (std::numbers::pi * 1e6), 1e-12);  // large-A limit
  EXPECT_THROW(saturation_describing_function(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(saturation_describing_function(-1.0, 1.0), std::invalid_argument);
}

TEST(DescribingFunction, InverseRoundTrips) {
  const double level = 1.745;
  for (double alpha : {1.0, 0.999999, 0.99, 0.93, 0.5, 0.1, 1e-3}) {
    const double amplitude = saturation_amplitude_for_gain(alpha, level);
    EXPECT_GE(amplitude, level);
    EXPECT_NEAR(saturation_describing_function(amplitude, level), alpha, 1e-13) << alpha;
  }
  EXPECT_EQ(saturation_amplitude_for_gain(1.0, level), level);
  EXPECT_THROW(saturation_amplitude_for_gain(0.0, level), std::invalid_argument);
  EXPECT_THROW(saturation_amplitude_for_gain(1.1, level), std::invalid_argument);
}

// Triple integrator with u = -K x: s^3 + k2 s^2 + k1 s + k0. Scaling k2 (or k1) by alpha keeps
// it stable (Routh) exactly while alpha k1 k2 > k0, so alpha_min = k0 / (k1 k2); scaling k0 by
// alpha < 1 never destabilises it, so alpha_min = 0.
TEST(GainMargin, TripleIntegratorMatchesRouthHurwitz) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3), B = Eigen::MatrixXd::Zero(3, 1), K(1, 3);
  A(0, 1) = A(1, 2) = 1;
  B(2, 0) = 1;
  K << 6, 11, 6;  // poles -1, -2, -3
  for (int channel : {1, 2}) {
    const LoopGainMargin margin = saturation_gain_margin(A, B, K, channel);
    EXPECT_NEAR(margin.alpha_min_eigen, 6.0 / 66.0, 1e-9) << channel;
    EXPECT_NEAR(margin.alpha_min_nyquist, 6.0 / 66.0, 1e-9) << channel;
  }
  const LoopGainMargin free = saturation_gain_margin(A, B, K, 0);
  EXPECT_EQ(free.alpha_min_eigen, 0.0);
  EXPECT_EQ(free.alpha_min_nyquist, 0.0);
}

TEST(GainMargin, RejectsAnUnstableLoopAndBadSizes) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3), B = Eigen::MatrixXd::Zero(3, 1), K(1, 3);
  A(0, 1) = A(1, 2) = 1;
  B(2, 0) = 1;
  K << 100, 1, 1;  // k1 k2 < k0: unstable
  EXPECT_THROW(saturation_gain_margin(A, B, K, 1), std::invalid_argument);
  K << 6, 11, 6;
  EXPECT_THROW(saturation_gain_margin(A, B, K, 3), std::invalid_argument);
  EXPECT_THROW(saturation_gain_margin(A, Eigen::MatrixXd::Zero(3, 2), K, 1), std::invalid_argument);
}

struct PaperLoop {
  Eigen::MatrixXd A{4, 4}, B{4, 1}, K{1, 4};
  PaperLoop() {
    // Paper 000: printed A, B of equation (5) and the printed K (u = -K x).
    A << 0, 1, 0, 0, 37.70, 0, 3.36, 29.4, 0, 0, 0, 1, -8.37, 0, 20.64, -62.71;
    B << 0, -9.86, 0, 21.0;
    K << -556.3, -95.7, -217.3, -44.3;
  }
};

TEST(GainMargin, PaperGyroChannelTwoWaysAgree) {
  const PaperLoop loop;
  const LoopGainMargin margin = saturation_gain_margin(loop.A, loop.B, loop.K, 1);
  EXPECT_NEAR(margin.alpha_min_nyquist, margin.alpha_min_eigen, 1e-9);
  EXPECT_NEAR(margin.alpha_min_eigen, 0.9257, 5e-5);                // papers.md
  EXPECT_NEAR(-1.0 / margin.alpha_min_nyquist, -1.080, 5e-4);       // the paper's Nyquist reading
  const double level = 100.0 * std::numbers::pi / 180.0;            // gyro range 100 deg/s
  const double bound = saturation_amplitude_for_gain(margin.alpha_min_eigen, level) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(bound, 118.9, 0.05);  // deg/s, papers.md

  // Just above alpha_min the loop is stable, just below it is not.
  auto abscissa = [&](double alpha) {
    Eigen::MatrixXd scaled = loop.K;
    scaled(0, 1) *= alpha;
    return (loop.A - loop.B * scaled).eigenvalues().real().maxCoeff();
  };
  EXPECT_LT(abscissa(margin.alpha_min_eigen + 1e-6), 0.0);
  EXPECT_GT(abscissa(margin.alpha_min_eigen - 1e-6), 0.0);
}

TEST(NyquistLocus, CrossesTheRealAxisAtMinusOneOverAlphaMin) {
  const PaperLoop loop;
  const LoopGainMargin margin = saturation_gain_margin(loop.A, loop.B, loop.K, 1);
  const auto locus = nyquist_locus(loop.A, loop.B, loop.K, 1, 1e-2, 1e3, 20001);
  ASSERT_EQ(locus.size(), 20001u);
  EXPECT_NEAR(locus.front().first, 1e-2, 1e-15);
  EXPECT_NEAR(locus.back().first, 1e3, 1e-9);
  // The real-axis crossing nearest to the left of -1 lies at -1/alpha_min (to grid resolution).
  double nearest = -1e300;
  for (size_t i = 1; i < locus.size(); ++i) {
    const auto a = locus[i - 1].second, b = locus[i].second;
    if ((a.imag() < 0) != (b.imag() < 0)) {
      const double re = a.real() + (b.real() - a.real()) * (-a.imag()) / (b.imag() - a.imag());
      if (re <= -1.0 && re > nearest) nearest = re;
    }
  }
  EXPECT_NEAR(nearest, -1.0 / margin.alpha_min_nyquist, 1e-4);
  // At each frequency the locus is k2 g2 / (1 + sum_{j != 2} k_j g_j), checked directly.
  const double w = locus[5000].first;
  const Eigen::MatrixXcd resolvent =
      std::complex<double>(0, w) * Eigen::MatrixXcd::Identity(4, 4) - loop.A.cast<std::complex<double>>();
  const Eigen::VectorXcd g = resolvent.inverse() * loop.B.cast<std::complex<double>>();
  const std::complex<double> expected =
      loop.K(0, 1) * g[1] / (1.0 + loop.K(0, 0) * g[0] + loop.K(0, 2) * g[2] + loop.K(0, 3) * g[3]);
  EXPECT_LT(std::abs(locus[5000].second - expected), 1e-12 * std::abs(expected));
  EXPECT_THROW(nyquist_locus(loop.A, loop.B, loop.K, 1, 0.0, 1.0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::control
