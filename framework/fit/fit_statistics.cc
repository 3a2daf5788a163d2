#include "framework/fit/fit_statistics.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace rigflow::fit {

FitStatistics fit_statistics(const FitProblem& problem, const Eigen::VectorXd& z) {
  const int np = problem.num_parameters(), nu = problem.num_unknowns();
  Eigen::VectorXd r;
  problem.residuals(z, r);
  Eigen::MatrixXd J;
  problem.jacobian(z, J);
  // In physical units: d r / d value = d r / d z / scale.
  for (int i = 0; i < np; ++i) J.col(i) /= problem.scale(i);
  const Eigen::MatrixXd A = J.transpose() * J;
  Eigen::MatrixXd S = A.topLeftCorner(np, np);
  if (nu > np) {  // eliminate the segment states
    const Eigen::MatrixXd Ann = A.bottomRightCorner(nu - np, nu - np);
    const Eigen::MatrixXd Ang = A.bottomLeftCorner(nu - np, np);
    S -= Ang.transpose() * Ann.ldlt().solve(Ang);
  }
  FitStatistics s;
  s.values = problem.values(z);
  s.degrees_of_freedom = std::max(1, problem.num_compared_residuals() - nu);
  s.sigma2 = r.squaredNorm() / s.degrees_of_freedom;
  // Normalised information: unit diagonal, so the eigenvalues compare the parameters' directions.
  Eigen::VectorXd d = S.diagonal().cwiseMax(1e-300).cwiseSqrt();
  const Eigen::MatrixXd N = d.cwiseInverse().asDiagonal() * S * d.cwiseInverse().asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(N);
  const Eigen::VectorXd lambda = eigen.eigenvalues();
  s.condition = lambda[0] > 0 ? lambda[np - 1] / lambda[0] : std::numeric_limits<double>::infinity();
  // The inverse of N, regularised just enough that a singular N gives correlations of +-1.
  const Eigen::MatrixXd Ninv =
      eigen.eigenvectors() * (lambda.array().max(1e-14 * lambda[np - 1])).inverse().matrix().asDiagonal() *
      eigen.eigenvectors().transpose();
  const Eigen::MatrixXd cov = s.sigma2 * d.cwiseInverse().asDiagonal() * Ninv * d.cwiseInverse().asDiagonal();
  s.standard_errors = cov.diagonal().cwiseSqrt();
  s.lower95 = s.values - kNormal975 * s.standard_errors;
  s.upper95 = s.values + kNormal975 * s.standard_errors;
  const Eigen::VectorXd sd = cov.diagonal().cwiseSqrt();
  s.correlation = sd.cwiseInverse().asDiagonal() * cov * sd.cwiseInverse().asDiagonal();
  for (int k = 0; k < np; ++k) {
    if (lambda[k] > kSingularRatio * lambda[np - 1]) break;
    Indistinct group;
    const Eigen::VectorXd v = eigen.eigenvectors().col(k);
    for (int i = 0; i < np; ++i)
      if (std::abs(v[i]) > 0.2) group.parameters.push_back(i);
    if (group.parameters.size() >= 2) group.correlation = s.correlation(group.parameters[0], group.parameters[1]);
    s.indistinct.push_back(group);
  }
  return s;
}

}  // namespace rigflow::fit
