// Poles, transmission zeros and a stability verdict for a linear model, as `rigflow linearize`
// prints them (docs/control.md, "Poles, zeros and stability").
//
//   pole p of A (continuous):  natural frequency wn = |p|, damping zeta = -Re p / |p|,
//                              time constant tau = -1 / Re p (negative for a growing mode);
//   pole z of Ad (discrete, period T): the same of s = ln(z) / T, the continuous pole that
//                              z = exp(s T) samples; MATLAB's `damp` and python-control's `damp`
//                              use the same definitions.
//   transmission zeros of a square (C, D): the finite generalised eigenvalues of the pencil
//     [A B; C D] - s [I 0; 0 0] (Emami-Naeini & Van Dooren, Automatica 18, 1982), by Eigen's QZ.
//
// Verdict: continuous, "unstable" if some Re p > tol, else "marginal" if some |Re p| <= tol, else
// "stable"; discrete, the same with |z| - 1. tol = 1e-7 max(1, max |p|) for the finite-difference
// Jacobians the models come from. A pole on the boundary repeated without as many eigenvectors (a
// double integrator) grows like t^k: unstable, not marginal.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

namespace rigflow::control {

struct PoleDescription {
  std::complex<double> pole;
  double natural_frequency;  // rad/s; 0 for a pole at s = 0 (z = 1)
  double damping;            // NaN for a pole at s = 0
  double time_constant;      // s; +inf on the stability boundary, negative for a growing mode
  double magnitude;          // |z| for a discrete pole, |p| for a continuous one
};

enum class Stability { kStable, kMarginal, kUnstable };

struct PoleReport {
  double sample_period = 0;            // 0: continuous
  std::vector<PoleDescription> poles;  // ascending natural frequency, a conjugate pair together
  Stability stability = Stability::kStable;
  std::string verdict;  // "stable", "unstable: 2 poles in the right half-plane (+0.05 ± 4.4i)", ...
  std::vector<std::complex<double>> unstable_poles;  // the ones the verdict names
  std::vector<std::complex<double>> boundary_poles;  // on the imaginary axis / the unit circle
};

// The poles of A (sample_period 0) or of Ad (sample_period > 0) described and judged.
PoleReport describe_poles(const Eigen::MatrixXd& A, double sample_period = 0.0);

// Transmission zeros of a square model (B n x m, C m x n, D m x m), ascending magnitude.
// Throws std::invalid_argument if C, D are not square with B.
std::vector<std::complex<double>> transmission_zeros(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                     const Eigen::MatrixXd& C, const Eigen::MatrixXd& D);

// "-2.53", "+0.0233 ± 4.12i" (a pair written once), six significant digits.
std::string pole_text(std::complex<double> p);

}  // namespace rigflow::control
