#include "framework/cvode_linear_solver.h"

#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#ifdef RIGFLOW_HAVE_KLU
#include <sunlinsol/sunlinsol_klu.h>
#endif

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "framework/column_groups.h"
#include "framework/error.h"

namespace rigflow {

namespace cvode_linear_solver_cc {  // named: the framework is compiled in unity batches

void check(int flag, const char* function) {
  if (flag < 0) throw SimulationError(std::string(function) + " failed with flag " + std::to_string(flag));
}

template <typename T>
T* created(T* object, const char* function) {
  if (!object) throw SimulationError(std::string(function) + " failed");
  return object;
}

}  // namespace cvode_linear_solver_cc
using namespace cvode_linear_solver_cc;

CvodeLinearSolver::CvodeLinearSolver(void* memory, N_Vector y, SUNContext context, const CompiledDiagram& compiled,
                                     Workspace& ws, const SolverSpec& solver, CVRhsFn rhs, void* user,
                                     CVLsJacFn jacobian)
    : memory_(memory), rhs_(rhs), user_(user), compiled_(compiled), workspace_(&ws) {
  const sunindextype n = N_VGetLength(y);
  const int states = compiled.num_states();
  // The pattern is composed only where it can matter: auto on a small system takes dense anyway.
  const bool needs_pattern = solver.linear_solver != LinearSolverKind::kDense &&
                             solver.linear_solver != LinearSolverKind::kKrylov &&
                             !(solver.linear_solver == LinearSolverKind::kAuto && states < kAutoDenseBelowStates);
  if (needs_pattern && states > 0) pattern_ = diagram_jacobian_pattern(compiled);
  choice_ = choose_linear_solver(solver.linear_solver, states, needs_pattern && states > 0 ? &pattern_ : nullptr);
  if (states == 0) choice_ = {LinearSolverKind::kDense, "dense: no continuous state"};
  switch (choice_.kind) {
    case LinearSolverKind::kAuto:
    case LinearSolverKind::kDense:
      matrix_ = created(SUNDenseMatrix(n, n, context), "SUNDenseMatrix");
      linear_ = created(SUNLinSol_Dense(y, matrix_, context), "SUNLinSol_Dense");
      break;
    case LinearSolverKind::kBanded: {
      const sunindextype upper = pattern_.upper_bandwidth(), lower = pattern_.lower_bandwidth();
      matrix_ = created(SUNBandMatrix(n, upper, lower, context), "SUNBandMatrix");
      linear_ = created(SUNLinSol_Band(y, matrix_, context), "SUNLinSol_Band");
      break;
    }
    case LinearSolverKind::kKrylov:
      linear_ = created(SUNLinSol_SPGMR(y, SUN_PREC_NONE, 0, context), "SUNLinSol_SPGMR");
      break;
    case LinearSolverKind::kSparse:
      attach_sparse(y, context, jacobian);
      return;
  }
  check(CVodeSetLinearSolver(memory_, linear_, matrix_), "CVodeSetLinearSolver");
}

void CvodeLinearSolver::attach_sparse(N_Vector y, SUNContext context, CVLsJacFn jacobian) {
#ifdef RIGFLOW_HAVE_KLU
  storage_ = pattern_.with_diagonal();
  structural_.resize(static_cast<size_t>(storage_.nonzeros()));
  for (int j = 0; j < storage_.size; ++j)
    for (int p = storage_.column_starts[j]; p < storage_.column_starts[j + 1]; ++p)
      structural_[p] = pattern_.contains(storage_.row_indices[p], j);
  if (AnalyticJacobian::available(compiled_)) {
    analytic_ = std::make_unique<AnalyticJacobian>(compiled_, storage_);
    choice_.reason += ", analytic Jacobian (every block knows its own)";
  } else {
    groups_ = group_columns(pattern_);
    choice_.reason += ", Jacobian by finite differences in " + std::to_string(groups_.size()) + " column groups";
  }
  const sunindextype n = storage_.size;
  matrix_ = created(SUNSparseMatrix(n, n, storage_.nonzeros(), CSC_MAT, context), "SUNSparseMatrix");
  linear_ = created(SUNLinSol_KLU(y, matrix_, context), "SUNLinSol_KLU");
  weights_ = created(N_VClone(y), "N_VClone");
  check(CVodeSetLinearSolver(memory_, linear_, matrix_), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(memory_, jacobian), "CVodeSetJacFn");
#else
  (void)y, (void)context, (void)jacobian;
  throw SimulationError("linear_solver: sparse needs KLU, and this build has none (RIGFLOW_WITH_KLU=OFF)");
#endif
}

CvodeLinearSolver::~CvodeLinearSolver() {
  if (linear_) SUNLinSolFree(linear_);
  if (matrix_) SUNMatDestroy(matrix_);
  if (weights_) N_VDestroy(weights_);
}

// The chain rule on the blocks' own Jacobians at y: the outputs are computed there first (the
// last right-hand side CVODE evaluated may have been at another point).
int CvodeLinearSolver::fill_analytic(realtype t, N_Vector y, double* values) {
  Frame& frame = workspace_->frame;
  double* saved = frame.states;
  frame.states = N_VGetArrayPointer(y);
  frame.inside_solver = true;
  int flag = 0;
  try {
    compiled_.calc_outputs(*workspace_, t);
    analytic_->evaluate(*workspace_, values);
  } catch (const std::exception&) {
    flag = -1;  // the right-hand side reports the same failure with its message
  }
  frame.states = saved;
  frame.inside_solver = false;
  return flag;
}

// Forward differences, one right-hand side per column group. Each column's increment is the
// one CVODE's own dense difference quotient takes: sqrt(unit roundoff) times |y_j|, but no less
// than a floor scaled by the step, the size of f and the state's error weight.
int CvodeLinearSolver::fill_jacobian(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, N_Vector perturbed,
                                     N_Vector f_perturbed) {
  CVodeGetErrWeights(memory_, weights_);
  realtype h = 0.0;
  CVodeGetCurrentStep(memory_, &h);
  const int n = storage_.size;
  const double srur = std::sqrt(DBL_EPSILON);
  const double f_norm = N_VWrmsNorm(fy, weights_);
  const double min_increment = f_norm != 0.0 ? 1000.0 * std::abs(h) * DBL_EPSILON * n * f_norm : 1.0;
  const double* y_data = N_VGetArrayPointer(y);
  const double* fy_data = N_VGetArrayPointer(fy);
  const double* w = N_VGetArrayPointer(weights_);
  double* perturbed_data = N_VGetArrayPointer(perturbed);
  const double* f_data = N_VGetArrayPointer(f_perturbed);
  sunindextype* starts = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rows = SUNSparseMatrix_IndexValues(J);
  double* values = SUNSparseMatrix_Data(J);
  // CVODE zeroes the whole matrix, structure included, before asking for it.
  std::copy(storage_.column_starts.begin(), storage_.column_starts.end(), starts);
  std::copy(storage_.row_indices.begin(), storage_.row_indices.end(), rows);
  if (analytic_) return fill_analytic(t, y, values);
  const auto increment = [&](int j) { return std::max(srur * std::abs(y_data[j]), min_increment / w[j]); };
  N_VScale(1.0, y, perturbed);
  for (const std::vector<int>& group : groups_) {
    for (int j : group) perturbed_data[j] += increment(j);
    const int flag = rhs_(t, perturbed, f_perturbed, user_);
    ++own_rhs_evaluations_;
    if (flag != 0) return flag;
    for (int j : group) {
      const double step = increment(j);
      perturbed_data[j] = y_data[j];
      for (int p = storage_.column_starts[j]; p < storage_.column_starts[j + 1]; ++p) {
        const int i = storage_.row_indices[p];
        values[p] = structural_[p] ? (f_data[i] - fy_data[i]) / step : 0.0;
      }
    }
  }
  return 0;
}

}  // namespace rigflow
