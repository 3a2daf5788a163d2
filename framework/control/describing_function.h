// Describing-function analysis of a saturation inside a state-feedback loop (paper 000,
// equations (8)-(10), Fig. 4).
//
//   alpha(A) = (2/pi) [asin(s) + s sqrt(1 - s^2)],  s = level / A,  for A > level; 1 otherwise.
//
// The loop: plant dx/dt = A x + B u, u = -K_alpha x where K_alpha is K with column `channel`
// (the saturated measurement) scaled by alpha. Its characteristic equation
//   1 + sum_j k_j g_j(s) + (alpha - 1) k_c g_c(s) = 0,  g(s) = (sI - A)^-1 B,
// is rewritten as -1/alpha = k_c g_c(s) / (1 + sum_{j != c} k_j g_j(s))  (equation (9)).
#pragma once

#include <Eigen/Core>
#include <complex>
#include <utility>
#include <vector>

namespace rigflow::control {

// alpha(A) for a saturation at +-level fed by a sine of amplitude A >= 0. Throws
// std::invalid_argument for level <= 0 or amplitude < 0.
double saturation_describing_function(double amplitude, double level);

// The amplitude A >= level at which alpha(A) = alpha (alpha = 1 gives A = level), found by a
// bracketing solve (alpha(A) decreases strictly for A > level). Throws std::invalid_argument
// for alpha outside (0, 1] or level <= 0.
double saturation_amplitude_for_gain(double alpha, double level);

// The smallest alpha in (0, 1] such that A - B K_alpha is stable for every gain in [alpha, 1],
// computed two independent ways: from the real-axis crossings of the Nyquist locus of
// equation (9), and by bisection on the eigenvalues of A - B K_alpha. 0 when the loop is stable
// for every alpha in (0, 1]. B must have one column (one actuator), K one row. Throws
// std::invalid_argument on mismatched sizes, a bad channel, or a loop unstable at alpha = 1.
struct LoopGainMargin {
  double alpha_min_nyquist;
  double alpha_min_eigen;
};
LoopGainMargin saturation_gain_margin(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& K,
                                      int channel);

// The locus of equation (9), k_c g_c(jw) / (1 + sum_{j != c} k_j g_j(jw)), at `points`
// frequencies spaced logarithmically in [w_min, w_max] (rad/s). Returns (w, value) pairs.
std::vector<std::pair<double, std::complex<double>>> nyquist_locus(const Eigen::MatrixXd& A,
                                                                   const Eigen::MatrixXd& B,
                                                                   const Eigen::MatrixXd& K, int channel,
                                                                   double w_min, double w_max, int points);

}  // namespace rigflow::control
