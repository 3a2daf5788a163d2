// The linear solver inside CVODE's Newton iteration (BDF), named in a diagram's
// `simulation.solver.linear_solver`, and how `auto` chooses one from the size and the density
// of the Jacobian's pattern (framework/jacobian_pattern.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rigflow {

struct JacobianPattern;

enum class LinearSolverKind {
  kAuto,    // chosen per diagram by choose_linear_solver
  kDense,   // dense LU, Jacobian by CVODE's own finite differences (one evaluation per column)
  kSparse,  // KLU sparse LU, Jacobian by column-grouped finite differences on the pattern
  kBanded,  // banded LU with the pattern's bandwidths, CVODE's banded finite differences
  kKrylov,  // GMRES (SPGMR) on Jacobian-vector products, no preconditioner: no matrix at all
};

// "auto", "dense", "sparse", "banded", "krylov".
const char* linear_solver_name(LinearSolverKind kind);
const std::vector<std::string>& linear_solver_names();
std::optional<LinearSolverKind> linear_solver_from_name(const std::string& name);

// Whether this build has SUNDIALS' KLU solver (the CMake option RIGFLOW_WITH_KLU).
bool klu_available();

// Below this many states `auto` takes dense LU without looking further: the matrix is small,
// and the pattern is not worth composing (the pendulum of bench/tlip_bench has 4).
constexpr int kAutoDenseBelowStates = 100;
// Above this share of nonzeros `auto` takes dense LU: sparse LU's bookkeeping would cost more
// than it saves.
constexpr double kAutoDenseAboveDensity = 0.1;

struct LinearSolverChoice {
  LinearSolverKind kind = LinearSolverKind::kDense;
  std::string reason;  // for --stats: "auto: 3000 states, 0.07 % nonzero: sparse"
};

// What runs for `requested` on a system of `states` states with `pattern` (null when the
// caller has not composed one: then auto can only decide on size, so it composes one whenever
// `states` reaches kAutoDenseBelowStates). Without KLU, auto takes banded where the band is
// narrow, else dense.
LinearSolverChoice choose_linear_solver(LinearSolverKind requested, int states, const JacobianPattern* pattern);

}  // namespace rigflow
