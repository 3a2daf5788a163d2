#include "framework/fit/fit_solver.h"

#include <unsupported/Eigen/NonLinearOptimization>

namespace rigflow::fit {

namespace {

// The functor shape MINPACK's port expects.
struct Residuals {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  const FitProblem& problem;
  int inputs() const { return problem.num_unknowns(); }
  int values() const { return problem.num_residuals(); }
  int operator()(const Eigen::VectorXd& z, Eigen::VectorXd& r) const {
    Eigen::VectorXd out;
    problem.residuals(z, out);
    r = out;
    return 0;
  }
  int df(const Eigen::VectorXd& z, Eigen::MatrixXd& J) const {
    Eigen::MatrixXd out;
    problem.jacobian(z, out);
    J = out;
    return 0;
  }
};

std::string reason_text(Eigen::LevenbergMarquardtSpace::Status status, double tolerance, int max_evaluations) {
  using namespace Eigen::LevenbergMarquardtSpace;
  const std::string tol = std::to_string(tolerance);
  switch (status) {
    case RelativeReductionTooSmall: return "the relative reduction of the sum of squares fell below the tolerance";
    case RelativeErrorTooSmall: return "the relative change of the unknowns fell below the tolerance";
    case RelativeErrorAndReductionTooSmall: return "the sum of squares and the unknowns stopped changing";
    case CosinusTooSmall: return "the residuals are orthogonal to the Jacobian's columns (a stationary point)";
    case TooManyFunctionEvaluation:
      return "it reached the limit of " + std::to_string(max_evaluations) + " evaluations (--max-evaluations)";
    case FtolTooSmall: return "no further reduction of the sum of squares is possible (at machine precision)";
    case XtolTooSmall: return "no further improvement of the unknowns is possible (at machine precision)";
    case GtolTooSmall: return "the gradient vanished at machine precision";
    case ImproperInputParameters: return "the problem has more unknowns than residuals or bad settings";
    default: return "status " + std::to_string(static_cast<int>(status));
  }
}

}  // namespace

SolveResult solve(const FitProblem& problem, const Eigen::VectorXd& start, const SolveSettings& settings) {
  Residuals functor{problem};
  Eigen::LevenbergMarquardt<Residuals> lm(functor);
  lm.parameters.maxfev = settings.max_evaluations;
  lm.parameters.ftol = settings.tolerance;
  lm.parameters.xtol = settings.tolerance;
  SolveResult result;
  result.z = start;
  const auto status = lm.minimize(result.z);
  result.z = problem.clamped(result.z);
  using namespace Eigen::LevenbergMarquardtSpace;
  result.converged = status == RelativeReductionTooSmall || status == RelativeErrorTooSmall ||
                     status == RelativeErrorAndReductionTooSmall || status == CosinusTooSmall ||
                     status == FtolTooSmall || status == XtolTooSmall || status == GtolTooSmall;
  result.reason = reason_text(status, settings.tolerance, settings.max_evaluations);
  result.iterations = lm.iter;
  result.evaluations = lm.nfev;
  result.jacobians = lm.njev;
  Eigen::VectorXd r;
  problem.residuals(result.z, r);
  result.cost = 0.5 * r.squaredNorm();
  return result;
}

}  // namespace rigflow::fit
