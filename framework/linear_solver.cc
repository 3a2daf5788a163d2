#include "framework/linear_solver.h"

#include <sstream>

#include "framework/jacobian_pattern.h"

namespace rigflow {

namespace {
const std::vector<std::string> kLinearSolverNames = {"auto", "dense", "sparse", "banded", "krylov"};
}  // namespace

const char* linear_solver_name(LinearSolverKind kind) {
  return kLinearSolverNames[static_cast<size_t>(kind)].c_str();
}

const std::vector<std::string>& linear_solver_names() { return kLinearSolverNames; }

std::optional<LinearSolverKind> linear_solver_from_name(const std::string& name) {
  for (size_t i = 0; i < kLinearSolverNames.size(); ++i)
    if (kLinearSolverNames[i] == name) return static_cast<LinearSolverKind>(i);
  return std::nullopt;
}

bool klu_available() {
#ifdef RIGFLOW_HAVE_KLU
  return true;
#else
  return false;
#endif
}

LinearSolverChoice choose_linear_solver(LinearSolverKind requested, int states, const JacobianPattern* pattern) {
  std::ostringstream why;
  if (requested != LinearSolverKind::kAuto) {
    why << linear_solver_name(requested) << ": asked for by simulation.solver.linear_solver";
    return {requested, why.str()};
  }
  why << "auto: " << states << " states";
  if (states < kAutoDenseBelowStates || !pattern) {
    why << " (fewer than " << kAutoDenseBelowStates << "): dense";
    return {LinearSolverKind::kDense, why.str()};
  }
  const double density = pattern->density();
  why << ", " << pattern->nonzeros() << " Jacobian nonzeros (" << 100.0 * density << " %)";
  if (density > kAutoDenseAboveDensity) {
    why << ", more than " << 100.0 * kAutoDenseAboveDensity << " %: dense";
    return {LinearSolverKind::kDense, why.str()};
  }
  if (klu_available()) {
    why << ": sparse";
    return {LinearSolverKind::kSparse, why.str()};
  }
  const int band = pattern->lower_bandwidth() + pattern->upper_bandwidth() + 1;
  if (band * 10 <= states) {
    why << ", band " << band << " wide, this build has no KLU: banded";
    return {LinearSolverKind::kBanded, why.str()};
  }
  why << ", this build has no KLU and the band is " << band << " wide: dense";
  return {LinearSolverKind::kDense, why.str()};
}

}  // namespace rigflow
