#include "framework/control/dare.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <complex>
#include <optional>
#include <stdexcept>
#include <string>

#include "framework/control/riccati_input.h"

namespace rigflow::control {

namespace {

void check_sizes(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                 const Eigen::MatrixXd& R, const Eigen::MatrixXd& N) {
  check_riccati_input("DARE", A, B, Q, R);
  if (N.size() > 0 && (N.rows() != A.rows() || N.cols() != B.cols()))
    throw std::invalid_argument("DARE: N must be " + std::to_string(A.rows()) + "x" + std::to_string(B.cols()) +
                                ", got " + size_text(N));
  if (!N.allFinite()) throw std::invalid_argument("DARE: the matrices must be finite");
}

// PBH test: (A, B) is stabilisable iff rank [A - lambda I, B] = n for every eigenvalue with
// |lambda| >= 1. The rank is judged by the smallest singular value, relative to the size of
// [A, B] (an uncontrollable mode computed in floating point leaves ~1e-15 there). Returns the
// first mode that fails, if any.
std::optional<std::complex<double>> unstabilisable_discrete_mode(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::Index n = A.rows(), m = B.cols();
  const Eigen::VectorXcd eigenvalues = A.eigenvalues();
  Eigen::MatrixXd AB(n, n + m);
  AB << A, B;
  const double tolerance = 1e-9 * std::max(1.0, AB.norm());
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::complex<double> lambda = eigenvalues[i];
    if (std::abs(lambda) < 1.0) continue;
    Eigen::MatrixXcd pencil = AB.cast<std::complex<double>>();
    pencil.leftCols(n).diagonal().array() -= lambda;
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(pencil);
    if (svd.singularValues()(n - 1) <= tolerance) return lambda;
  }
  return std::nullopt;
}

std::string mode_text(std::complex<double> lambda) {
  return std::to_string(lambda.real()) + (lambda.imag() >= 0 ? "+" : "") + std::to_string(lambda.imag()) +
         "i (|lambda| = " + std::to_string(std::abs(lambda)) + " >= 1)";
}

// Structure-preserving doubling for X = A^T X (I + G X)^-1 A + H (G = B R^-1 B^T, H = Q):
//   A' = A (I + G H)^-1 A,  G' = G + A (I + G H)^-1 G A^T,  H' = H + A^T H (I + G H)^-1 A.
// H_k converges quadratically to the stabilising solution when one exists; it doubles the
// horizon of the Riccati recursion at each step, so 2^k steps of it are done in k.
Eigen::MatrixXd doubling(Eigen::MatrixXd A, Eigen::MatrixXd G, Eigen::MatrixXd H) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + G * H);
    const Eigen::MatrixXd WA = W.solve(A);   // (I + G H)^-1 A
    const Eigen::MatrixXd WG = W.solve(G);   // (I + G H)^-1 G
    const Eigen::MatrixXd next_H = H + A.transpose() * H * WA;
    G = G + A * WG * A.transpose();
    A = A * WA;
    const double change = (next_H - H).norm();
    H = 0.5 * (next_H + next_H.transpose());
    G = 0.5 * (G + G.transpose()).eval();
    if (!H.allFinite() || !G.allFinite() || !A.allFinite()) break;
    // Relative, so that a tiny Q is not taken as converged; A_k -> 0 quadratically, so the
    // change does fall to rounding level.
    if (change <= 1e-13 * H.norm()) return H;
  }
  throw std::invalid_argument(
      "DARE: no stabilising solution (the doubling iteration did not converge: (Q, A) may have an unobservable mode "
      "on the unit circle)");
}

// K = (R + B^T P B)^-1 (B^T P A + N^T) for the solution P.
Eigen::MatrixXd gain_from(const Eigen::MatrixXd& P, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                          const Eigen::MatrixXd& R, const Eigen::MatrixXd& N) {
  const Eigen::MatrixXd cross = N.size() > 0 ? N : Eigen::MatrixXd::Zero(A.rows(), B.cols());
  return (R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A + cross.transpose());
}

}  // namespace

Eigen::MatrixXd solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R, const Eigen::MatrixXd& N) {
  check_sizes(A, B, Q, R, N);
  const Eigen::LLT<Eigen::MatrixXd> r_factor(R);
  if (r_factor.info() != Eigen::Success) throw std::invalid_argument("DARE: R is not positive definite");
  if (const auto mode = unstabilisable_discrete_mode(A, B))
    throw std::invalid_argument("DARE: (A, B) is not stabilisable: the mode at eigenvalue " + mode_text(*mode) +
                                " cannot be moved by B");
  Eigen::MatrixXd A_bar = A, Q_bar = Q;
  if (N.size() > 0) {
    A_bar -= B * r_factor.solve(N.transpose());
    Q_bar -= N * r_factor.solve(N.transpose());
    Q_bar = 0.5 * (Q_bar + Q_bar.transpose()).eval();
  }
  const Eigen::MatrixXd G = B * r_factor.solve(B.transpose());
  // The doubling converges to the stabilising solution when (Q_bar, A_bar) is detectable; with a
  // mode |lambda| >= 1 that Q_bar does not see it may converge to another solution, or none
  // (docs/control.md), so such a mode is named when it fails.
  auto undetectable = [&]() {
    const auto mode = unstabilisable_discrete_mode(A_bar.transpose(), Q_bar);  // PBH test of (A_bar^T, Q_bar)
    return mode ? "; (Q, A) is not detectable: the mode at eigenvalue " + mode_text(*mode) +
                      " is not seen by the state cost, which this solver (doubling) needs"
                : std::string();
  };
  Eigen::MatrixXd P;
  try {
    P = doubling(A_bar, 0.5 * (G + G.transpose()), Q_bar);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(e.what() + undetectable());
  }

  // The result must really be the stabilising solution (the doubling converges to a fixed point
  // only then, but a near-critical problem deserves the check).
  const double radius = closed_loop_spectral_radius(A, B, gain_from(P, A, B, R, N));
  if (!(radius < 1.0))
    throw std::invalid_argument("DARE: no stabilising solution (the closed loop has an eigenvalue of modulus " +
                                std::to_string(radius) + ")" + undetectable());
  return P;
}

Eigen::MatrixXd dlqr_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                          const Eigen::MatrixXd& R, const Eigen::MatrixXd& N) {
  return gain_from(solve_dare(A, B, Q, R, N), A, B, R, N);
}

double closed_loop_spectral_radius(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& K) {
  const Eigen::MatrixXd closed_loop = A - B * K;
  return closed_loop.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace rigflow::control
