// The checks solve_care and solve_dare make of their matrices before solving.
#pragma once

#include <Eigen/Core>
#include <string>

namespace rigflow::control {

// "2x3".
std::string size_text(const Eigen::MatrixXd& m);

// Throws std::invalid_argument, its message starting with `equation` ("CARE", "DARE"), unless A
// is n x n (n > 0), B n x m (m > 0), Q n x n, R m x m, all finite, and Q and R symmetric.
void check_riccati_input(const std::string& equation, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

}  // namespace rigflow::control
