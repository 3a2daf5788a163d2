#include "framework/control/care.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <stdexcept>
#include <string>

#include "framework/control/riccati_input.h"

namespace rigflow::control {

namespace {

// log |det M| from an LU factorisation (the determinant itself over- or underflows easily).
double log_abs_determinant(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) {
  double sum = 0;
  const Eigen::MatrixXd& factors = lu.matrixLU();
  for (Eigen::Index i = 0; i < factors.rows(); ++i) sum += std::log(std::abs(factors(i, i)));
  return sum;
}

}  // namespace

Eigen::MatrixXd solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R) {
  check_riccati_input("CARE", A, B, Q, R);
  const Eigen::Index n = A.rows();
  Eigen::LLT<Eigen::MatrixXd> r_factor(R);
  if (r_factor.info() != Eigen::Success) throw std::invalid_argument("CARE: R must be positive definite");
  const Eigen::MatrixXd G = B * r_factor.solve(B.transpose());  // B R^-1 B^T

  // Hamiltonian H = [A, -G; -Q, -A^T]. Its eigenvalues pair as (lambda, -lambda); the stable
  // invariant subspace, spanned by [I; P], is the null space of sign(H) + I.
  Eigen::MatrixXd Z(2 * n, 2 * n);
  Z << A, -G, -Q, -A.transpose();

  // Newton iteration for the sign function, Z <- (Z / c + c Z^-1) / 2, with Byers' determinant
  // scaling c = |det Z|^(1/2n), which brings eigenvalues of very different size to the unit
  // circle together and makes convergence fast (typically 6-10 iterations).
  bool converged = false;
  for (int iteration = 0; iteration < 100; ++iteration) {
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(Z);
    const double log_det = log_abs_determinant(lu);
    if (!std::isfinite(log_det))
      throw std::invalid_argument(
          "CARE: the Hamiltonian has an eigenvalue on the imaginary axis; (A, B) is not stabilisable or (Q, A) "
          "has an unobservable mode on the imaginary axis");
    const Eigen::MatrixXd inverse = lu.inverse();
    // Scale only while far from convergence; near the end unscaled steps converge quadratically.
    const double c = iteration < 20 ? std::exp(log_det / static_cast<double>(2 * n)) : 1.0;
    const Eigen::MatrixXd next = 0.5 * (Z / c + c * inverse);
    const double change = (next - Z).lpNorm<1>();
    Z = next;
    if (!Z.allFinite()) break;
    if (change <= 1e-14 * Z.lpNorm<1>() * std::sqrt(static_cast<double>(2 * n))) {
      converged = true;
      break;
    }
  }
  if (!converged)
    throw std::invalid_argument(
        "CARE: the matrix sign iteration did not converge; the Hamiltonian has eigenvalues on or near the imaginary "
        "axis ((A, B) not stabilisable or (Q, A) not detectable)");

  // (sign(H) + I) [I; P] = 0  =>  [W12; W22 + I] P = -[W11 + I; W21], solved in least squares.
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + I;
  rhs << -(Z.topLeftCorner(n, n) + I), -Z.bottomLeftCorner(n, n);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(lhs);
  if (qr.rank() < n)
    throw std::invalid_argument("CARE: no stabilising solution (the stable subspace of the Hamiltonian is not a graph)");
  Eigen::MatrixXd P = qr.solve(rhs);
  P = 0.5 * (P + P.transpose()).eval();
  if (!P.allFinite()) throw std::invalid_argument("CARE: no finite stabilising solution");

  // Check that the result really is the stabilising solution.
  const Eigen::MatrixXd closed_loop = A - G * P;
  const Eigen::VectorXcd poles = closed_loop.eigenvalues();
  for (Eigen::Index i = 0; i < poles.size(); ++i)
    if (!(poles[i].real() < 0))
      throw std::invalid_argument("CARE: no stabilising solution (closed loop has an eigenvalue with real part " +
                                  std::to_string(poles[i].real()) + ")");
  return P;
}

Eigen::MatrixXd lqr_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                         const Eigen::MatrixXd& R) {
  const Eigen::MatrixXd P = solve_care(A, B, Q, R);
  return R.llt().solve(B.transpose() * P);
}

}  // namespace rigflow::control
