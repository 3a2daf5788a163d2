// Peaks of the impulse-response coefficients of a stable linear system:
//
//   c_j = max_{t >= 0} |[exp(Acl t)]_(row, j)|   and the time t_j where it is reached,
//
// used by the switching ("distinctive") condition of paper 000, equation (19):
// |x_row(t)| <= sum_j c_j |x_j(0)| for dx/dt = Acl x. Computed on a fine time grid over a
// horizon set by the slowest eigenvalue, each maximum then refined by golden-section search.
#pragma once

#include <Eigen/Core>

namespace rigflow::control {

struct PeakCoefficients {
  Eigen::VectorXd coefficients;  // c_j, one per column of Acl
  Eigen::VectorXd times;         // t_j (s)
};

// `row` is zero-based. Throws std::invalid_argument if Acl is not square, row is out of range,
// or Acl is not asymptotically stable (the maximum over t >= 0 would not exist).
PeakCoefficients peak_coefficients(const Eigen::MatrixXd& Acl, int row);

}  // namespace rigflow::control
