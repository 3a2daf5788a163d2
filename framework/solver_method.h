// The offline solver methods: named in a diagram's `simulation.solver.method` and by
// `rigflow run --solver`, read once into this enum (every other place compares the enum).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rigflow {

enum class SolverMethod {
  kBdf,    // CVODE, backward differentiation formulas with a dense Newton solver (stiff problems)
  kAdams,  // CVODE, Adams-Moulton with fixed-point iteration (non-stiff problems)
  kRk4,    // classic fourth-order Runge-Kutta, fixed step
  kEuler,  // forward Euler, fixed step
};

// "bdf", "adams", "rk4", "euler".
const char* solver_method_name(SolverMethod method);
// Every name, in the order above (for messages and command-line choices).
const std::vector<std::string>& solver_method_names();
// The method called `name`, or none.
std::optional<SolverMethod> solver_method_from_name(const std::string& name);

// True for the CVODE methods (variable step, zero crossings located), false for the fixed-step ones.
inline bool is_variable_step(SolverMethod method) {
  return method == SolverMethod::kBdf || method == SolverMethod::kAdams;
}

}  // namespace rigflow
