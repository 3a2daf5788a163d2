// The least-squares solve of a FitProblem: Levenberg–Marquardt from Eigen's unsupported
// NonLinearOptimization module (a port of MINPACK's lmder), with the Jacobian of
// FitProblem::jacobian (central differences). See docs/fit.md for why these.
#pragma once

#include <Eigen/Core>
#include <string>

#include "framework/fit/fit_problem.h"

namespace rigflow::fit {

struct SolveResult {
  Eigen::VectorXd z;  // the last iterate
  bool converged = false;
  std::string reason;  // why it stopped, in words
  long iterations = 0, evaluations = 0, jacobians = 0;
  double cost = 0;     // half the sum of squared (weighted) residuals at z
};

struct SolveSettings {
  int max_evaluations = 200;  // residual evaluations (each Jacobian counts apart)
  double tolerance = 1e-10;   // relative reduction of the sum of squares, and of the step
};

SolveResult solve(const FitProblem& problem, const Eigen::VectorXd& start, const SolveSettings& settings);

}  // namespace rigflow::fit
