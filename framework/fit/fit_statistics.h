// What a converged fit says about its parameters: the covariance of the estimates from the
// Jacobian of the weighted residuals at the solution, s^2 (J^T J)^-1 with s^2 the weighted sum
// of squares over its degrees of freedom, marginalised over the estimated segment states (the
// Schur complement); standard errors, 95 % intervals (normal quantile: the degrees of freedom
// are in the thousands), the correlation matrix, and the groups of parameters that the data
// cannot tell apart (a near-singular information matrix).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "framework/fit/fit_problem.h"

namespace rigflow::fit {

struct Indistinct {
  std::vector<int> parameters;  // indices
  double correlation = 0;       // of the first two
};

struct FitStatistics {
  Eigen::VectorXd values, standard_errors, lower95, upper95;
  Eigen::MatrixXd correlation;
  double sigma2 = 0;  // the weighted residual variance s^2
  int degrees_of_freedom = 0;
  double condition = 0;  // of the normalised information matrix
  std::vector<Indistinct> indistinct;
};

inline constexpr double kNormal975 = 1.959963984540054;
// Below this ratio of the smallest to the largest eigenvalue of the normalised information
// matrix, the parameters of the smallest eigenvector cannot be told apart.
inline constexpr double kSingularRatio = 1e-9;

FitStatistics fit_statistics(const FitProblem& problem, const Eigen::VectorXd& z);

}  // namespace rigflow::fit
