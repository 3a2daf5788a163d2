#include "framework/solver_method.h"

namespace rigflow {

const char* solver_method_name(SolverMethod method) {
  switch (method) {
    case SolverMethod::kAdams: return "adams";
    case SolverMethod::kRk4: return "rk4";
    case SolverMethod::kEuler: return "euler";
    case SolverMethod::kBdf: break;
  }
  return "bdf";
}

const std::vector<std::string>& solver_method_names() {
  static const std::vector<std::string> names = {"bdf", "adams", "rk4", "euler"};
  return names;
}

std::optional<SolverMethod> solver_method_from_name(const std::string& name) {
  for (SolverMethod method : {SolverMethod::kBdf, SolverMethod::kAdams, SolverMethod::kRk4, SolverMethod::kEuler})
    if (name == solver_method_name(method)) return method;
  return std::nullopt;
}

}  // namespace rigflow
