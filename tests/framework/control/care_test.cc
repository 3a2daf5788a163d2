// The CARE solver (matrix sign function) against two independent methods written here:
// Kleinman's Newton iteration on Lyapunov equations (started from Bass's stabilising gain), and
// the eigenvector method on the Hamiltonian. Plus the printed example of paper 000.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>

#include "framework/control/care.h"

namespace rigflow::control {
namespace {

// Solves M^T X + X M + N = 0 by the Kronecker form (small n only), independent of the solver.
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& M, const Eigen::MatrixXd& N) {
  const Eigen::Index n = M.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd kron(n * n, n * n);
  // vec(M^T X + X M) = (I kron M^T + M^T kron I) vec(X)
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) kron.block(i * n, j * n, n, n) = I(i, j) * M.transpose() + M(j, i) * I;
  const Eigen::VectorXd x = kron.partialPivLu().solve(-Eigen::Map<const Eigen::VectorXd>(N.data(), n * n));
  Eigen::MatrixXd X = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  return 0.5 * (X + X.transpose());
}

bool is_stable(const Eigen::MatrixXd& M) { return (M.eigenvalues().real().array() < 0).all(); }

// Kleinman (1968): P_k from (A - B K_k)^T P + P (A - B K_k) + Q + K_k^T R K_k = 0,
// K_{k+1} = R^-1 B^T P_k. The first gain comes from Bass's method: with A + beta I anti-stable,
// (A + beta I) Z + Z (A + beta I)^T = 2 B B^T has Z > 0 for (A, B) controllable, and
// K_0 = B^T Z^-1 puts every eigenvalue of A - B K_0 on Re s = -beta. The smallest beta that
// works keeps K_0 moderate (a large K_0 makes the first Lyapunov solves inaccurate).
Eigen::MatrixXd kleinman(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                         const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows();
  const double beta = std::max(0.0, -A.eigenvalues().real().minCoeff()) + 0.5;
  const Eigen::MatrixXd shifted = A + beta * Eigen::MatrixXd::Identity(n, n);
  // shifted Z + Z shifted^T - 2 B B^T = 0  is  M^T Z + Z M + N = 0 with M = shifted^T.
  const Eigen::MatrixXd Z = solve_lyapunov(shifted.transpose(), -2.0 * B * B.transpose());
  Eigen::MatrixXd K = B.transpose() * Z.inverse();
  EXPECT_TRUE(is_stable(A - B * K)) << "Bass's gain should stabilise";
  Eigen::MatrixXd P;
  for (int k = 0; k < 200; ++k) {
    const Eigen::MatrixXd closed = A - B * K;
    const Eigen::MatrixXd next = solve_lyapunov(closed, Q + K.transpose() * R * K);
    // Stop at the rounding floor: the change no longer falls below 1e-13 relative.
    const bool done = k > 0 && (next - P).norm() <= 1e-13 * next.norm();
    P = next;
    K = R.llt().solve(B.transpose() * P);
    if (done) break;
  }
  return P;
}

// The eigenvector method (MacFarlane 1963, Potter 1966): P = X2 X1^-1 from the eigenvectors of
// the Hamiltonian that belong to its stable eigenvalues.
Eigen::MatrixXd eigenvector_method(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                   const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -B * R.inverse() * B.transpose(), -Q, -A.transpose();
  Eigen::EigenSolver<Eigen::MatrixXd> solver(H);
  Eigen::MatrixXcd stable(2 * n, n);
  Eigen::Index count = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    if (solver.eigenvalues()[i].real() < 0) stable.col(count++) = solver.eigenvectors().col(i);
  EXPECT_EQ(count, n);
  const Eigen::MatrixXcd P = stable.bottomRows(n) * stable.topRows(n).inverse();
  EXPECT_LT(P.imag().norm(), 1e-8 * P.norm());
  return P.real();
}

// The PBH distance to uncontrollability at the eigenvalues of A, relative to |[A B]|: the
// accuracy any CARE solver can reach degrades as it goes to 0, so near-uncontrollable draws are
// not a fair comparison of methods and are skipped.
double relative_controllability(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd AB(n, n + m);
  AB << A, B;
  const Eigen::VectorXcd poles = A.eigenvalues();
  double smallest = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::MatrixXcd pencil = AB.cast<std::complex<double>>();
    pencil.leftCols(n).diagonal().array() -= poles[i];
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(pencil);
    smallest = std::min(smallest, svd.singularValues()[n - 1]);
  }
  return smallest / AB.norm();
}

double relative_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                         const Eigen::MatrixXd& R, const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd PBRB = P * B * R.llt().solve(B.transpose()) * P;
  const Eigen::MatrixXd residual = A.transpose() * P + P * A - PBRB + Q;
  const double scale = (A.transpose() * P).norm() + (P * A).norm() + PBRB.norm() + Q.norm();
  return residual.norm() / scale;
}

TEST(Care, RandomStabilisableSystemsAgreeWithTwoIndependentMethods) {
  std::mt19937 generator(20240607);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> states(1, 8);
  auto random = [&](int rows, int cols) {
    Eigen::MatrixXd M(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) M(i, j) = normal(generator);
    return M;
  };
  int unstable_open_loop = 0, skipped = 0;
  double worst_residual = 0, worst_newton = 0, worst_eigen = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = states(generator);
    const int m = 1 + trial % std::min(n, 3);
    const Eigen::MatrixXd A = random(n, n) * (0.5 + trial % 4);
    const Eigen::MatrixXd B = random(n, m);
    const Eigen::MatrixXd C = random(n, n);
    const Eigen::MatrixXd Q = C.transpose() * C + 1e-3 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd S = random(m, m);
    const Eigen::MatrixXd R = S.transpose() * S + 0.1 * Eigen::MatrixXd::Identity(m, m);
    if (relative_controllability(A, B) < 1e-2) {
      ++skipped;
      continue;
    }
    if (!is_stable(A)) ++unstable_open_loop;
    SCOPED_TRACE("trial " + std::to_string(trial) + ", n = " + std::to_string(n) + ", m = " + std::to_string(m));

    const Eigen::MatrixXd P = solve_care(A, B, Q, R);
    const double residual = relative_residual(A, B, Q, R, P);
    worst_residual = std::max(worst_residual, residual);
    EXPECT_LT(residual, 1e-9);
    EXPECT_LT((P - P.transpose()).norm(), 1e-12 * P.norm());
    EXPECT_GT(P.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff(), 0.0);  // Q > 0 => P > 0
    const Eigen::MatrixXd K = lqr_gain(A, B, Q, R);
    EXPECT_TRUE(is_stable(A - B * K));

    const Eigen::MatrixXd P_newton = kleinman(A, B, Q, R);
    worst_newton = std::max(worst_newton, (P - P_newton).norm() / P.norm());
    EXPECT_LT((P - P_newton).norm(), 1e-8 * P.norm());
    const Eigen::MatrixXd P_eigen = eigenvector_method(A, B, Q, R);
    worst_eigen = std::max(worst_eigen, (P - P_eigen).norm() / P.norm());
    EXPECT_LT((P - P_eigen).norm(), 1e-8 * P.norm());
  }
  EXPECT_GT(unstable_open_loop, 50);  // the sample really exercises stabilisation
  EXPECT_LT(skipped, 50);
  std::cout << "compared " << 200 - skipped << " systems (" << unstable_open_loop << " open-loop unstable), skipped "
            << skipped << " nearly uncontrollable draws; worst relative residual " << worst_residual
            << ", worst relative difference to Kleinman " << worst_newton << ", to the eigenvector method "
            << worst_eigen << "\n";
}

TEST(Care, ScalarCaseMatchesClosedForm) {
  // a p + p a - p^2 b^2 / r + q = 0  =>  p = r (a + sqrt(a^2 + b^2 q / r)) / b^2
  const double a = 3.0, b = 2.0, q = 5.0, r = 0.7;
  const Eigen::MatrixXd P = solve_care(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                                       Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
  EXPECT_NEAR(P(0, 0), r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b), 1e-13);
}

TEST(Care, PaperPrintedModelGivesPrintedGain) {
  // Paper 000, equation (5) as printed; Q = diag(10, 0.1, 10, 0.1), R = 1.
  Eigen::MatrixXd A(4, 4), B(4, 1);
  A << 0, 1, 0, 0, 37.70, 0, 3.36, 29.4, 0, 0, 0, 1, -8.37, 0, 20.64, -62.71;
  B << 0, -9.86, 0, 21.0;
  const Eigen::Vector4d q(10, 0.1, 10, 0.1);
  const Eigen::MatrixXd K = lqr_gain(A, B, q.asDiagonal().toDenseMatrix(), Eigen::MatrixXd::Identity(1, 1));
  ASSERT_EQ(K.rows(), 1);
  ASSERT_EQ(K.cols(), 4);
  const double printed[4] = {-510.2, -87.7, -199.6, -40.5};  // papers.md, "the printed A gives"
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(K(0, j), printed[j], 0.05) << "K[" << j << "]";
}

TEST(Care, RejectsBadInput) {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(solve_care(Eigen::MatrixXd::Zero(2, 3), I2, I2, I2), std::invalid_argument);
  EXPECT_THROW(solve_care(I2, Eigen::MatrixXd::Zero(3, 1), I2, I2), std::invalid_argument);
  EXPECT_THROW(solve_care(I2, I2, I2, -I2), std::invalid_argument);  // R not positive definite
  Eigen::MatrixXd not_symmetric = I2;
  not_symmetric(0, 1) = 1;
  EXPECT_THROW(solve_care(I2, I2, not_symmetric, I2), std::invalid_argument);
  // An unstable mode the input cannot reach: not stabilisable.
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1, 0, 0, 2;
  B << 1, 0;
  EXPECT_THROW(solve_care(A, B, I2, Eigen::MatrixXd::Identity(1, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::control
