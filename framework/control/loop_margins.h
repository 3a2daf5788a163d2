// Classical stability margins of a single loop from its frequency response (docs/control.md,
// "Loop margins"). The loop transfer L(s) is that of a negative-feedback loop, so the loop is
// closed by 1 + L = 0; S = 1 / (1 + L) and T = L / (1 + L).
//
//   gain crossover wc:  |L(j wc)| = 1;   phase margin PM = arg(-L(j wc)) in (-180, 180] degrees;
//                                         delay margin PM / wc (PM taken in [0, 360) degrees, rad)
//   phase crossover wp: arg L(j wp) = -180 deg; gain margin GM = 1 / |L(j wp)| (infinite if none)
//   Ms = max |S(jw)|, Mt = max |T(jw)|, bandwidth: the first w where |T| falls below |T(0)|/sqrt 2
//
// With several crossings the worst is reported, as MATLAB's `margin` and python-control's
// `stability_margins` do: the gain margin closest to 1 (in dB), the phase margin smallest in
// magnitude, the smallest delay margin. Every crossing is also listed.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <functional>
#include <vector>

namespace rigflow::control {

using FrequencyResponse = std::function<std::complex<double>(double w)>;  // L(j w), w in rad/s

struct LoopMargins {
  double gain_margin;        // factor; +inf when L never crosses the negative real axis
  double gain_margin_db;     // 20 log10(gain_margin)
  double phase_crossover;    // rad/s; NaN when there is none
  double phase_margin;       // degrees; +inf when |L| never crosses 1
  double gain_crossover;     // rad/s; NaN when there is none
  double delay_margin;       // s; +inf when |L| never crosses 1
  double sensitivity_peak;   // Ms = max |S(jw)| on the grid, refined
  double sensitivity_peak_frequency;
  double complementary_sensitivity_peak;  // Mt = max |T(jw)|
  double complementary_sensitivity_peak_frequency;
  // The symmetric (sigma = 0) disk margin of Seiler, Packard & Gahinet, "An introduction to disk
  // margins", IEEE Control Systems 40(5), 2020: alpha = 1 / (max_w |S - T| / 2), that is
  // alpha = 2 / max_w |(1 - L) / (1 + L)|; the loop stays stable for every simultaneous gain and
  // phase change in the disk, i.e. gains in [(2 - alpha)/(2 + alpha), (2 + alpha)/(2 - alpha)]
  // (the upper +inf and the lower 0 once alpha >= 2) or phases within +-2 atan(alpha/2). A
  // guarantee only if the loop as it is (L) is closed-loop stable.
  double disk_margin;             // alpha
  double disk_margin_frequency;   // rad/s where |S - T| peaks
  double disk_gain_margin_low, disk_gain_margin_high;  // factors
  double disk_phase_margin;       // degrees
  double bandwidth;          // rad/s; NaN when |T| stays above |T(0)|/sqrt 2 on the grid or T(0) = 0
  std::vector<double> gain_crossovers, phase_crossovers;  // every crossing found, ascending
};

// The margins of L on a grid of `points` log-spaced frequencies in [w_min, w_max], each crossing
// refined by bisection to machine precision. L(0) is evaluated for the DC gain of T (an
// integrator, L(0) infinite, gives T(0) = 1). Throws std::invalid_argument for a bad band or
// fewer than 2 points.
LoopMargins loop_margins(const FrequencyResponse& loop, double w_min, double w_max, int points);
// The same on a grid of ascending positive frequencies (at least 2).
LoopMargins loop_margins(const FrequencyResponse& loop, const std::vector<double>& grid);

// The band that adapts to a model: [0.01 x the smallest, 100 x the largest] nonzero magnitude of
// `roots` (poles and zeros); [0.01, 100] rad/s if there is none.
std::pair<double, double> frequency_band(const Eigen::VectorXcd& roots);

// Grid size for a band: 200 points a decade, at least 1000.
int grid_points(double w_min, double w_max);

// The grid for a model with these poles and zeros: grid_points log-spaced over frequency_band,
// and around every lightly damped root (damping |zeta| < 0.05, natural frequency wn in the band)
// 41 more points spaced zeta wn / 4 apart (at least 1e-6 wn), so that a resonance narrower than
// the log spacing (1.2 %) has its peak and both of its crossings of |L| = 1 between grid points.
std::vector<double> adaptive_grid(const Eigen::VectorXcd& roots);

// The loop seen from a signal of a closed loop, given the linear model of the sensitivity
// S(s) = C (sI - A)^-1 B + D from an additive perturbation d at the signal to the signal itself
// (d included), as linearize_diagram gives it: L(jw) = 1 / S(jw) - 1. The band covers the
// closed-loop poles (eigenvalues of A) and the zeros of S, which are the open-loop poles of L
// (eigenvalues of A - B C / D; S(inf) = D = 1 for a strictly proper L).
struct SensitivityModel {
  Eigen::MatrixXd A, B, C, D;  // SISO
};
LoopMargins margins_from_sensitivity(const SensitivityModel& S);

// L(jw) = 1 / S(jw) - 1 of that model, and the grid margins_from_sensitivity evaluates it on
// (adaptive_grid of the closed-loop poles and the zeros of S), for pictures of the loop.
std::complex<double> loop_response(const SensitivityModel& S, double w);
std::vector<double> loop_grid(const SensitivityModel& S);

// True if the model's L is zero at every frequency of its band (the signal is on no loop, or a
// limited block holds the loop open at the operating point): |S(jw) - 1| <= 1e-9 everywhere.
bool loop_is_open(const SensitivityModel& S);

}  // namespace rigflow::control
