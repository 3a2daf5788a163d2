// The linear solver of CVODE's Newton iteration for one CvodeIntegrator: dense, KLU sparse with
// a column-grouped finite-difference Jacobian on the diagram's pattern, banded, or GMRES
// (framework/linear_solver.h). Included only by cvode_integrator.cc; the SUNDIALS types stay
// out of the public headers.
#pragma once

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>

#include <vector>

#include <memory>

#include "framework/analytic_jacobian.h"
#include "framework/compiled_diagram.h"
#include "framework/diagram_spec.h"
#include "framework/jacobian_pattern.h"
#include "framework/linear_solver.h"

namespace rigflow {

class CvodeLinearSolver {
 public:
  // Chooses (choose_linear_solver), creates and attaches to `memory` the linear solver for
  // `solver.linear_solver`. `rhs(t, y, ydot, user)` is the right-hand side CVODE was given and
  // `user` its user data (the sparse Jacobian evaluates it); `jacobian` is the CVODE callback
  // that forwards to fill_jacobian (CVODE hands it `user`, which only the caller can cast). Throws SimulationError if a SUNDIALS
  // call fails, or for `sparse` in a build without KLU.
  CvodeLinearSolver(void* memory, N_Vector y, SUNContext context, const CompiledDiagram& compiled, Workspace& ws,
                    const SolverSpec& solver, CVRhsFn rhs, void* user, CVLsJacFn jacobian);
  ~CvodeLinearSolver();
  CvodeLinearSolver(const CvodeLinearSolver&) = delete;
  CvodeLinearSolver& operator=(const CvodeLinearSolver&) = delete;

  const LinearSolverChoice& choice() const { return choice_; }
  // Right-hand sides evaluated by the column-grouped finite differences (sparse) since
  // construction; CVODE counts those of its own (CVodeGetNumLinRhsEvals).
  long own_rhs_evaluations() const { return own_rhs_evaluations_; }
  long jacobian_nonzeros() const { return pattern_.nonzeros(); }
  int column_groups() const { return static_cast<int>(groups_.size()); }
  bool analytic() const { return analytic_ != nullptr; }

  // The sparse Jacobian at (t, y), where f(t, y) = fy, into J (the KLU matrix); `perturbed` and
  // `f_perturbed` are scratch. Returns the right-hand side's flag if it failed, else 0.
  int fill_jacobian(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, N_Vector perturbed, N_Vector f_perturbed);

 private:
  int fill_analytic(realtype t, N_Vector y, double* values);
  void attach_sparse(N_Vector y, SUNContext context, CVLsJacFn jacobian);

  void* memory_;
  LinearSolverChoice choice_;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_ = nullptr;
  CVRhsFn rhs_;
  void* user_;
  JacobianPattern pattern_;            // df/dx's entries that can be nonzero
  JacobianPattern storage_;            // the pattern with the diagonal added (KLU's matrix)
  std::vector<char> structural_;       // per storage entry: in pattern_ (else it stays 0)
  std::vector<std::vector<int>> groups_;
  N_Vector weights_ = nullptr;         // CVODE's error weights, fetched per Jacobian
  long own_rhs_evaluations_ = 0;
  // Where every block knows its own Jacobian: df/dx by the chain rule, no finite differences.
  const CompiledDiagram& compiled_;
  Workspace* workspace_ = nullptr;
  std::unique_ptr<AnalyticJacobian> analytic_;
};

}  // namespace rigflow
