// control::solve_dare and dlqr_gain against scipy.linalg.solve_discrete_are
// (reference/c2d_dare_reference.py), a scalar DARE solved by hand, the residual and the
// closed loop, and the message of each failed condition.
#include "framework/control/dare.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

struct Problem {
  Eigen::MatrixXd A, B, Q, R, N, P, K;
};

Problem dare_problem(const std::string& name) {
  const auto rows = read_reference_csv("tests/framework/control/reference/dare_" + name + ".csv");
  Problem p;
  if (rows.size() != 7) {
    ADD_FAILURE() << name << ": expected 7 rows, got " << rows.size();
    return p;
  }
  p.A = reference_matrix(rows[0]);
  p.B = reference_matrix(rows[1]);
  p.Q = reference_matrix(rows[2]);
  p.R = reference_matrix(rows[3]);
  p.N = reference_matrix(rows[4]);
  p.P = reference_matrix(rows[5]);
  p.K = reference_matrix(rows[6]);
  return p;
}

// A^T P A - P - (A^T P B + N)(R + B^T P B)^-1 (B^T P A + N^T) + Q.
Eigen::MatrixXd residual(const Problem& p, const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd N = p.N.size() ? p.N : Eigen::MatrixXd::Zero(p.A.rows(), p.B.cols());
  const Eigen::MatrixXd G = p.B.transpose() * P * p.A + N.transpose();
  return p.A.transpose() * P * p.A - P - G.transpose() * (p.R + p.B.transpose() * P * p.B).inverse() * G + p.Q;
}

TEST(Dare, MatchesScipySolveDiscreteAre) {
  for (const std::string name : {"double_integrator_zoh", "four_state_zoh", "four_state_zoh_cross", "unstable_zoh_cross"}) {
    const Problem p = dare_problem(name);
    const Eigen::MatrixXd P = control::solve_dare(p.A, p.B, p.Q, p.R, p.N);
    EXPECT_LE((P - p.P).lpNorm<Eigen::Infinity>(), 1e-10 * p.P.lpNorm<Eigen::Infinity>()) << name << "\n" << P;
    EXPECT_LE(residual(p, P).lpNorm<Eigen::Infinity>(), 1e-11 * std::max(1.0, P.lpNorm<Eigen::Infinity>())) << name;
    EXPECT_LE((P - P.transpose()).norm(), 1e-14 * P.norm()) << name;
    const Eigen::MatrixXd K = control::dlqr_gain(p.A, p.B, p.Q, p.R, p.N);
    EXPECT_LE((K - p.K).lpNorm<Eigen::Infinity>(), 1e-10 * std::max(1.0, p.K.lpNorm<Eigen::Infinity>())) << name << "\n" << K;
    const double radius = control::closed_loop_spectral_radius(p.A, p.B, K);
    EXPECT_LT(radius, 1.0) << name;
    const Eigen::MatrixXd closed_loop = p.A - p.B * K;
    EXPECT_NEAR(closed_loop.eigenvalues().cwiseAbs().maxCoeff(), radius, 1e-15) << name;
  }
}

TEST(Dare, CrossTermChangesTheGain) {
  // The two four-state references differ only in N: the solver must not ignore it.
  const Problem with = dare_problem("four_state_zoh_cross"), without = dare_problem("four_state_zoh");
  EXPECT_GT((control::dlqr_gain(with.A, with.B, with.Q, with.R, with.N) -
             control::dlqr_gain(without.A, without.B, without.Q, without.R))
                .norm(),
            1e-3);
}

TEST(Dare, ScalarUnstablePlantInClosedForm) {
  // a = 2, b = 1, q = r = 1: p = 4p - 4p^2/(1 + p) + 1  <=>  p^2 - 4p - 1 = 0, p = 2 + sqrt(5);
  // k = 2p / (1 + p), and a - b k = 2 / (1 + p) = 0.2360..., inside the unit circle.
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(1, 1, 2.0), one = Eigen::MatrixXd::Ones(1, 1);
  const double p = 2.0 + std::sqrt(5.0);
  EXPECT_NEAR(control::solve_dare(a, one, one, one)(0, 0), p, 1e-13);
  EXPECT_NEAR(control::dlqr_gain(a, one, one, one)(0, 0), 2 * p / (1 + p), 1e-13);
  EXPECT_NEAR(control::closed_loop_spectral_radius(a, one, control::dlqr_gain(a, one, one, one)), 2 / (1 + p), 1e-13);
}

std::string error_of(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& N = Eigen::MatrixXd()) {
  try {
    control::solve_dare(A, B, Q, R, N);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Dare, SaysWhichConditionFailed) {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2), R = Eigen::MatrixXd::Ones(1, 1);
  const Eigen::MatrixXd B = Eigen::Vector2d(0, 1);
  // The unstable mode 1.5 is in the first state, which B does not reach.
  const Eigen::MatrixXd A = Eigen::Vector2d(1.5, 0.5).asDiagonal();
  EXPECT_NE(error_of(A, B, I, R).find("(A, B) is not stabilisable"), std::string::npos) << error_of(A, B, I, R);
  EXPECT_NE(error_of(A, B, I, R).find("1.5"), std::string::npos);
  // A mode on the unit circle that B cannot reach is not stabilisable either (|lambda| >= 1).
  EXPECT_NE(error_of(Eigen::Vector2d(-1.0, 0.5).asDiagonal(), B, I, R).find("not stabilisable"), std::string::npos);
  // The same unreachable mode, stable: fine.
  EXPECT_EQ(error_of(Eigen::Vector2d(0.5, 1.5).asDiagonal(), B, I, R), "");
  EXPECT_NE(error_of(Eigen::Vector2d(0.5, 1.5).asDiagonal(), B, I, -R).find("R is not positive definite"),
            std::string::npos);
  EXPECT_NE(error_of(Eigen::Vector2d(0.5, 1.5).asDiagonal(), B, I, 0 * R).find("R is not positive definite"),
            std::string::npos);
  // x[k+1] = x[k] + u with no state cost: P = 0 and K = 0 solve the equation, but the closed loop
  // keeps the eigenvalue 1, so there is no stabilising solution.
  const Eigen::MatrixXd one = Eigen::MatrixXd::Ones(1, 1);
  EXPECT_NE(error_of(one, one, 0 * one, one).find("no stabilising solution"), std::string::npos)
      << error_of(one, one, 0 * one, one);
  // Q = 0 with A = 2 unstable: a stabilising solution exists (p = 3), but the doubling needs
  // (Q, A) detectable, and the message says so rather than returning another solution.
  const std::string undetectable = error_of(2 * one, one, 0 * one, one);
  EXPECT_NE(undetectable.find("(Q, A) is not detectable"), std::string::npos) << undetectable;
  EXPECT_NE(undetectable.find("2.0"), std::string::npos) << undetectable;
}

TEST(Dare, RejectsBadSizesAndAsymmetry) {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2), R = Eigen::MatrixXd::Ones(1, 1);
  const Eigen::MatrixXd B = Eigen::Vector2d(0, 1), A = (Eigen::Matrix2d() << 1, 0.1, 0, 1).finished();
  EXPECT_NE(error_of(Eigen::MatrixXd::Zero(2, 3), B, I, R).find("A must be square"), std::string::npos);
  EXPECT_NE(error_of(A, Eigen::Vector3d(0, 0, 1), I, R).find("B must have 2 rows"), std::string::npos);
  EXPECT_NE(error_of(A, B, Eigen::MatrixXd::Identity(3, 3), R).find("Q must be 2x2"), std::string::npos);
  EXPECT_NE(error_of(A, B, I, Eigen::MatrixXd::Identity(2, 2)).find("R must be 1x1"), std::string::npos);
  EXPECT_NE(error_of(A, B, I, R, Eigen::MatrixXd::Zero(1, 2)).find("N must be 2x1"), std::string::npos);
  EXPECT_NE(error_of(A, B, (Eigen::Matrix2d() << 1, 1, 0, 1).finished(), R).find("Q must be symmetric"),
            std::string::npos);
  Eigen::MatrixXd nan_q = I;
  nan_q(0, 0) = std::nan("");
  EXPECT_NE(error_of(A, B, nan_q, R).find("finite"), std::string::npos);
  EXPECT_EQ(error_of(A, B, I, R), "");
}

}  // namespace
}  // namespace rigflow::testing
