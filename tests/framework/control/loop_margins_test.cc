// Loop margins against closed forms derived by hand in the comments (docs/control.md, "Loop
// margins"). Each loop is given as its frequency response L(jw), written out directly.
#include "framework/control/loop_margins.h"

#include <Eigen/Eigenvalues>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rigflow::control {
namespace {

using std::numbers::pi;
constexpr double kDegrees = 180.0 / pi;
const std::complex<double> kJ(0.0, 1.0);  // the imaginary unit (j: a loop index elsewhere in the batch)

LoopMargins margins(const FrequencyResponse& L) { return loop_margins(L, 1e-4, 1e4, 8001); }

// L = K / (s (s + 1) (s + 2)). Its denominator at s = jw is -3 w^2 + j (2 w - w^3): real at
// w = sqrt 2, where it is -6, so L = -K/6 and GM = 6/K. With K = sqrt 10, |L| = 1 at w = 1
// (w^2 (w^2 + 1) (w^2 + 4) = 10), and PM = 180 - 90 - atan 1 - atan 1/2 = 18.435 deg.
TEST(LoopMargins, ThirdOrderTypeOneLoopHasGainMarginSixOverK) {
  for (double K : {0.5, 1.0, 2.0, 4.0, std::sqrt(10.0)}) {
    const LoopMargins m = margins([K](double w) { return K / (kJ * w * (kJ * w + 1.0) * (kJ * w + 2.0)); });
    EXPECT_NEAR(m.phase_crossover, std::sqrt(2.0), 1e-9) << K;
    EXPECT_NEAR(m.gain_margin, 6.0 / K, 1e-9) << K;
    EXPECT_NEAR(m.gain_margin_db, 20 * std::log10(6.0 / K), 1e-8) << K;
  }
  const LoopMargins m =
      margins([](double w) { return std::sqrt(10.0) / (kJ * w * (kJ * w + 1.0) * (kJ * w + 2.0)); });
  EXPECT_NEAR(m.gain_crossover, 1.0, 1e-9);
  const double pm = 90.0 - 45.0 - std::atan(0.5) * kDegrees;
  EXPECT_NEAR(m.phase_margin, pm, 1e-7);
  EXPECT_NEAR(m.delay_margin, pm / kDegrees / 1.0, 1e-9);
  ASSERT_EQ(m.gain_crossovers.size(), 1u);
  ASSERT_EQ(m.phase_crossovers.size(), 1u);
}

// L = k / (s + 1)^3: the phase is -3 atan w, -180 deg at w = tan 60 deg = sqrt 3, where
// |L| = k / 4^(3/2) = k / 8: GM = 8 / k. With k = 2 sqrt 2, |L| = 1 where (1 + w^2)^(3/2) =
// 2^(3/2), w = 1, and PM = 180 - 3 x 45 = 45 deg; the delay margin is (pi/4) / 1 s.
TEST(LoopMargins, TripleLagLoop) {
  const double k = 2.0 * std::sqrt(2.0);
  const LoopMargins m = margins([k](double w) { return k / std::pow(kJ * w + 1.0, 3); });
  EXPECT_NEAR(m.phase_crossover, std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(m.gain_margin, 8.0 / k, 1e-9);
  EXPECT_NEAR(m.gain_crossover, 1.0, 1e-9);
  EXPECT_NEAR(m.phase_margin, 45.0, 1e-7);
  EXPECT_NEAR(m.delay_margin, pi / 4, 1e-9);
}

// A PI controller 2 + 1/s on the plant 1/(s + 1): L = (2s + 1) / (s (s + 1)).
//   |L| = 1: 4w^2 + 1 = w^2 (w^2 + 1), w^4 - 3w^2 - 1 = 0, wc^2 = (3 + sqrt 13) / 2.
//   arg L = atan 2w - 90 - atan w, so PM = 90 + atan 2wc - atan wc; the phase stays above
//   -180 deg: GM infinite.
//   T = (2s + 1) / (s^2 + 3s + 1): |T|^2 = 1/2 where 8x + 2 = x^2 + 7x + 1 (x = w^2), x^2 - x - 1
//   = 0: the bandwidth is sqrt of the golden ratio. d|T|^2/dx has the numerator -4x^2 - 2x - 3 < 0,
//   so Mt = |T(0)| = 1; |S|^2 = (x^2 + x) / (x^2 + 7x + 1) rises to 1: Ms = 1 (at w -> inf).
TEST(LoopMargins, PiControllerOnAFirstOrderPlant) {
  const LoopMargins m = margins([](double w) { return (2.0 * kJ * w + 1.0) / (kJ * w * (kJ * w + 1.0)); });
  const double wc = std::sqrt((3.0 + std::sqrt(13.0)) / 2.0);
  EXPECT_NEAR(m.gain_crossover, wc, 1e-9);
  EXPECT_NEAR(m.phase_margin, 90.0 + (std::atan(2 * wc) - std::atan(wc)) * kDegrees, 1e-7);
  EXPECT_TRUE(std::isinf(m.gain_margin));
  EXPECT_TRUE(std::isnan(m.phase_crossover));
  EXPECT_TRUE(m.phase_crossovers.empty());
  EXPECT_NEAR(m.bandwidth, std::sqrt((1.0 + std::sqrt(5.0)) / 2.0), 1e-9);
  EXPECT_NEAR(m.complementary_sensitivity_peak, 1.0, 1e-6);
  EXPECT_NEAR(m.sensitivity_peak, 1.0, 1e-6);
  EXPECT_LE(m.sensitivity_peak, 1.0);
}

// L = 1 / (s (s + 1)): T = 1 / (s^2 + s + 1), a second-order system with zeta = 1/2, whose
// peak is 1 / (2 zeta sqrt(1 - zeta^2)) = 2 / sqrt 3 at w = sqrt(1 - 2 zeta^2) = 1/sqrt 2;
// |T|^2 = 1/2 where (1 - x)^2 + x = 2: x = golden ratio.
// |S|^2 = x (x + 1) / ((1 - x)^2 + x): its derivative vanishes where -2x^2 + 2x + 1 = 0,
// x = (1 + sqrt 3) / 2, and there Ms^2 = 1 + 2 / sqrt 3.
// |L| = 1 where x (x + 1) = 1, x = (sqrt 5 - 1) / 2; PM = 90 - atan wc.
TEST(LoopMargins, SecondOrderPeaksAndBandwidth) {
  const LoopMargins m = margins([](double w) { return 1.0 / (kJ * w * (kJ * w + 1.0)); });
  EXPECT_NEAR(m.complementary_sensitivity_peak, 2.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(m.complementary_sensitivity_peak_frequency, 1.0 / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(m.sensitivity_peak, std::sqrt(1.0 + 2.0 / std::sqrt(3.0)), 1e-12);
  EXPECT_NEAR(m.sensitivity_peak_frequency, std::sqrt((1.0 + std::sqrt(3.0)) / 2.0), 1e-6);
  EXPECT_NEAR(m.bandwidth, std::sqrt((1.0 + std::sqrt(5.0)) / 2.0), 1e-9);
  const double wc = std::sqrt((std::sqrt(5.0) - 1.0) / 2.0);
  EXPECT_NEAR(m.gain_crossover, wc, 1e-9);
  EXPECT_NEAR(m.phase_margin, 90.0 - std::atan(wc) * kDegrees, 1e-7);
}

// An integrator behind a delay, L = k e^(-s tau) / s: |L| = 1 at w = k; the phase
// -90 deg - w tau reaches -180 deg at w tau = pi/2, 5pi/2, 9pi/2, ... (every crossing is one),
// with GM = w / k, the first one the worst: pi / (2 k tau). PM = 90 deg - k tau, and the
// delay margin is the extra delay the loop takes before it oscillates, pi / (2k) - tau.
TEST(LoopMargins, DelayedIntegratorReportsTheWorstOfSeveralPhaseCrossovers) {
  const double k = 1.0, tau = 0.5;
  const LoopMargins m = margins([=](double w) { return k * std::exp(-kJ * w * tau) / (kJ * w); });
  EXPECT_NEAR(m.gain_crossover, k, 1e-9);
  EXPECT_NEAR(m.phase_margin, 90.0 - k * tau * kDegrees, 1e-7);
  EXPECT_NEAR(m.delay_margin, pi / (2 * k) - tau, 1e-9);
  EXPECT_NEAR(m.phase_crossover, pi / (2 * tau), 1e-8);
  EXPECT_NEAR(m.gain_margin, pi / (2 * k * tau), 1e-8);
  ASSERT_GE(m.phase_crossovers.size(), 3u);
  EXPECT_NEAR(m.phase_crossovers[1], 5 * pi / (2 * tau), 1e-7);
}

// An unstable closed loop, L = 10 / (s + 1)^3 (beyond GM = 8/k < 1): the gain margin is below
// one and the phase margin negative, PM = 180 - 3 atan wc with wc = sqrt(10^(2/3) - 1).
TEST(LoopMargins, UnstableLoopHasAGainMarginBelowOne) {
  const LoopMargins m = margins([](double w) { return 10.0 / std::pow(kJ * w + 1.0, 3); });
  EXPECT_NEAR(m.gain_margin, 0.8, 1e-9);
  const double wc = std::sqrt(std::pow(10.0, 2.0 / 3.0) - 1.0);
  EXPECT_NEAR(m.phase_margin, 180.0 - 3 * std::atan(wc) * kDegrees, 1e-7);
  EXPECT_LT(m.phase_margin, 0.0);
  EXPECT_NEAR(m.delay_margin, (360.0 + m.phase_margin) / kDegrees / wc, 1e-9);
}

// The state-space route: S of the loop L = 1 / (s (s + 1)) closed around x1' = x2, x2' = -x2 + u
// with u = d - x1 (the perturbation d at u, the signal read after it): A = [[0, 1], [-1, -1]],
// B = [0; 1], C = [-1, 0], D = 1; its margins must be those of L.
TEST(LoopMargins, SensitivityModelGivesTheMarginsOfItsLoop) {
  SensitivityModel S;
  S.A = (Eigen::MatrixXd(2, 2) << 0, 1, -1, -1).finished();
  S.B = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  S.C = (Eigen::MatrixXd(1, 2) << -1, 0).finished();
  S.D = Eigen::MatrixXd::Ones(1, 1);
  EXPECT_FALSE(loop_is_open(S));
  const LoopMargins m = margins_from_sensitivity(S);
  const double wc = std::sqrt((std::sqrt(5.0) - 1.0) / 2.0);
  EXPECT_NEAR(m.gain_crossover, wc, 1e-9);
  EXPECT_NEAR(m.phase_margin, 90.0 - std::atan(wc) * kDegrees, 1e-7);
  EXPECT_NEAR(m.complementary_sensitivity_peak, 2.0 / std::sqrt(3.0), 1e-10);
  EXPECT_NEAR(m.sensitivity_peak, std::sqrt(1.0 + 2.0 / std::sqrt(3.0)), 1e-10);
  EXPECT_NEAR(m.bandwidth, std::sqrt((1.0 + std::sqrt(5.0)) / 2.0), 1e-9);
  EXPECT_TRUE(std::isinf(m.gain_margin));
}

// The disk margin of L = 1 / (s (s + 1)): S - T = (1 - L)/(1 + L) = (s^2 + s - 1)/(s^2 + s + 1);
// with x = w^2, |S - T|^2 = (x^2 + 3x + 1)/(x^2 - x + 1), whose derivative vanishes at x = 1:
// max |S - T| = sqrt 5 at w = 1, alpha = 2/sqrt 5, gains in [(2 - alpha)/(2 + alpha),
// (2 + alpha)/(2 - alpha)] = [1/phi^2, phi^2] (phi the golden ratio), phase +-2 atan(1/sqrt 5).
// A constant L = 3: |S - T| = 1/2 everywhere, alpha = 4 >= 2: gains 0 .. inf, phase 2 atan 2.
TEST(LoopMargins, DiskMarginOfASecondOrderLoopAndOfAConstantGain) {
  const LoopMargins m = margins([](double w) { return 1.0 / (kJ * w * (kJ * w + 1.0)); });
  const double phi = (1 + std::sqrt(5.0)) / 2;
  EXPECT_NEAR(m.disk_margin, 2 / std::sqrt(5.0), 1e-10);
  EXPECT_NEAR(m.disk_margin_frequency, 1.0, 1e-5);
  EXPECT_NEAR(m.disk_gain_margin_low, 1 / (phi * phi), 1e-10);
  EXPECT_NEAR(m.disk_gain_margin_high, phi * phi, 1e-9);
  EXPECT_NEAR(m.disk_phase_margin, 2 * std::atan(1 / std::sqrt(5.0)) * kDegrees, 1e-8);
  const LoopMargins constant = margins([](double) { return std::complex<double>(3.0, 0.0); });
  EXPECT_NEAR(constant.disk_margin, 4, 1e-12);
  EXPECT_EQ(constant.disk_gain_margin_low, 0.0);
  EXPECT_TRUE(std::isinf(constant.disk_gain_margin_high));
  EXPECT_NEAR(constant.disk_phase_margin, 2 * std::atan(2.0) * kDegrees, 1e-10);
}

TEST(LoopMargins, OpenSignalAndBadInput) {
  SensitivityModel S;  // a state the signal does not reach: S = 1
  S.A = -Eigen::MatrixXd::Identity(1, 1);
  S.B = Eigen::MatrixXd::Ones(1, 1);
  S.C = Eigen::MatrixXd::Zero(1, 1);
  S.D = Eigen::MatrixXd::Ones(1, 1);
  EXPECT_TRUE(loop_is_open(S));
  S.B = Eigen::MatrixXd::Ones(1, 2);
  EXPECT_THROW(margins_from_sensitivity(S), std::invalid_argument);
  const FrequencyResponse L = [](double w) { return 1.0 / (kJ * w); };
  EXPECT_THROW(loop_margins(L, 0.0, 1.0, 100), std::invalid_argument);
  EXPECT_THROW(loop_margins(L, 2.0, 1.0, 100), std::invalid_argument);
  EXPECT_THROW(loop_margins(L, 1.0, 2.0, 1), std::invalid_argument);
}

TEST(LoopMargins, BandAdaptsToPolesAndZeros) {
  Eigen::VectorXcd roots(3);
  roots << 0.0, std::complex<double>(-3, 4), -0.5;
  const auto [low, high] = frequency_band(roots);
  EXPECT_DOUBLE_EQ(low, 0.005);
  EXPECT_DOUBLE_EQ(high, 500.0);
  EXPECT_EQ(frequency_band(Eigen::VectorXcd::Zero(2)), std::make_pair(0.01, 100.0));
}

// A lightly damped resonance poking above |L| = 1 for 0.11 % of its frequency, less than the
// 1.2 % spacing of the log grid: L = k w0^2 / (s^2 + 2 zeta w0 s + w0^2), zeta = 5e-4, w0 = 10,
// k = 0.0015 (peak k / 2 zeta = 1.5). |L| = 1 where, with x = w^2,
//   x^2 - 2 w0^2 (1 - 2 zeta^2) x + w0^4 (1 - k^2) = 0,
// two roots 0.11 % apart; arg L = -atan2(2 zeta w0 w, w0^2 - w^2), PM = 180 + arg L. The model is
// S = 1 / (1 + L) = 1 - k w0^2 / (s^2 + 2 zeta w0 s + w0^2 (1 + k)), in controllable form.
TEST(LoopMargins, GridRefinedAroundALightlyDampedResonanceFindsBothCrossings) {
  const double zeta = 5e-4, w0 = 10, k = 0.0015;
  SensitivityModel S;
  S.A = (Eigen::MatrixXd(2, 2) << 0, 1, -w0 * w0 * (1 + k), -2 * zeta * w0).finished();
  S.B = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  S.C = (Eigen::MatrixXd(1, 2) << -k * w0 * w0, 0).finished();
  S.D = Eigen::MatrixXd::Ones(1, 1);
  const double a = 1 - 2 * zeta * zeta, root = std::sqrt(a * a - (1 - k * k));
  const double w_low = w0 * std::sqrt(a - root), w_high = w0 * std::sqrt(a + root);
  const LoopMargins m = margins_from_sensitivity(S);
  ASSERT_EQ(m.gain_crossovers.size(), 2u);
  EXPECT_NEAR(m.gain_crossovers[0], w_low, 1e-9);
  EXPECT_NEAR(m.gain_crossovers[1], w_high, 1e-9);
  const double pm_high = 180 - std::atan2(2 * zeta * w0 * w_high, w0 * w0 - w_high * w_high) * kDegrees;
  EXPECT_NEAR(m.gain_crossover, w_high, 1e-9);
  EXPECT_NEAR(m.phase_margin, pm_high, 1e-6);
  // The refinement is what finds them: the plain log grid has no point between the crossings.
  // (Its band: the closed-loop poles and the poles of L, as margins_from_sensitivity takes them.)
  const std::complex<double> pole_of_L(-zeta * w0, w0 * std::sqrt(1 - zeta * zeta));
  Eigen::VectorXcd roots(4);
  roots << S.A.eigenvalues(), pole_of_L, std::conj(pole_of_L);
  const auto band = frequency_band(roots);
  const LoopMargins plain = loop_margins([&](double w) { return loop_response(S, w); }, band.first, band.second,
                                         grid_points(band.first, band.second));
  EXPECT_TRUE(plain.gain_crossovers.empty());
}

}  // namespace
}  // namespace rigflow::control
