// The discrete-time algebraic Riccati equation (DARE) and the discrete LQR gain.
//
//   A^T P A - P - (A^T P B + N) (R + B^T P B)^-1 (B^T P A + N^T) + Q = 0,
//   P = P^T the stabilising solution, K = (R + B^T P B)^-1 (B^T P A + N^T),
// so that u[k] = -K x[k] minimises the sum of x^T Q x + 2 x^T N u + u^T R u and makes
// A - B K stable (|eigenvalues| < 1).
//
// A cross term N is removed by the substitution A <- A - B R^-1 N^T, Q <- Q - N R^-1 N^T; the
// equation left is solved by the structure-preserving doubling algorithm (Chu, Fan, Lin and
// Wang 2004; convergence: Lin and Xu 2006); see docs/control.md.
#pragma once

#include <Eigen/Core>

namespace rigflow::control {

// The stabilising solution P; N is n x m, or empty for none. Throws std::invalid_argument whose
// message says which condition failed: sizes; Q or R not symmetric; "R is not positive
// definite"; "(A, B) is not stabilisable" (an eigenvalue |lambda| >= 1 of A that B cannot move,
// by the PBH test); or "no stabilising solution" (e.g. (Q, A) with an unobservable mode on the
// unit circle), with ", (Q, A) is not detectable" added when a mode |lambda| >= 1 is not seen by
// Q - N R^-1 N^T: the doubling algorithm needs (Q, A) detectable, a stronger condition than the
// existence of the stabilising solution (e.g. Q = 0 with A unstable is refused).
Eigen::MatrixXd solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R, const Eigen::MatrixXd& N = Eigen::MatrixXd());

// K = (R + B^T P B)^-1 (B^T P A + N^T) with P = solve_dare(A, B, Q, R, N).
Eigen::MatrixXd dlqr_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                          const Eigen::MatrixXd& R, const Eigen::MatrixXd& N = Eigen::MatrixXd());

// Largest |eigenvalue| of A - B K (below 1 for a stabilising discrete gain).
double closed_loop_spectral_radius(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& K);

}  // namespace rigflow::control
