#include "framework/control/riccati_input.h"

#include <algorithm>
#include <stdexcept>

namespace rigflow::control {

std::string size_text(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

void check_riccati_input(const std::string& equation, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const auto n = A.rows(), m = B.cols();
  auto fail = [&](const std::string& message) { throw std::invalid_argument(equation + ": " + message); };
  if (n == 0 || A.cols() != n) fail("A must be square and non-empty, got " + size_text(A));
  if (B.rows() != n || m == 0) fail("B must have " + std::to_string(n) + " rows, got " + size_text(B));
  if (Q.rows() != n || Q.cols() != n)
    fail("Q must be " + std::to_string(n) + "x" + std::to_string(n) + ", got " + size_text(Q));
  if (R.rows() != m || R.cols() != m)
    fail("R must be " + std::to_string(m) + "x" + std::to_string(m) + ", got " + size_text(R));
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) fail("the matrices must be finite");
  if ((Q - Q.transpose()).norm() > 1e-12 * std::max(1.0, Q.norm())) fail("Q must be symmetric");
  if ((R - R.transpose()).norm() > 1e-12 * std::max(1.0, R.norm())) fail("R must be symmetric");
}

}  // namespace rigflow::control
