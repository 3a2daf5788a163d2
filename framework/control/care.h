// The continuous-time algebraic Riccati equation (CARE) and the LQR gain.
//
//   A^T P + P A - P B R^-1 B^T P + Q = 0,   P = P^T >= 0 the stabilising solution,
//   K = R^-1 B^T P, so that u = -K x makes A - B K stable.
//
// Solved by the matrix sign function of the Hamiltonian with determinant scaling
// (Roberts 1980; Byers 1987); see docs/control.md.
#pragma once

#include <Eigen/Core>

namespace rigflow::control {

// The stabilising solution P. Throws std::invalid_argument on mismatched sizes, a Q that is not
// symmetric, an R that is not symmetric positive definite, or a problem without a stabilising
// solution ((A, B) not stabilisable or (Q, A) with unobservable modes on the imaginary axis).
Eigen::MatrixXd solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R);

// K = R^-1 B^T P with P = solve_care(A, B, Q, R).
Eigen::MatrixXd lqr_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                         const Eigen::MatrixXd& R);

}  // namespace rigflow::control
