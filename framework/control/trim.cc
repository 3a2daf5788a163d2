#include "framework/control/trim.h"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "framework/block_evaluator.h"

namespace rigflow::control {

namespace {

// Which entry of z = [x; u] each fixed name refers to.
int variable_index(const Block& block, const BlockEvaluator& evaluator, const std::string& name) {
  const auto& states = block.state_names();
  for (size_t i = 0; i < states.size(); ++i)
    if (states[i] == name) return static_cast<int>(i);
  std::string port = name;
  int element = -1;
  const size_t bracket = name.find('[');
  if (bracket != std::string::npos) {
    if (name.back() != ']') throw std::invalid_argument("trim: '" + name + "': expected port[i]");
    const std::string index_text = name.substr(bracket + 1, name.size() - bracket - 2);
    size_t used = 0;
    try {
      element = std::stoi(index_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != index_text.size() || element < 0) throw std::invalid_argument("trim: '" + name + "': bad index");
    port = name.substr(0, bracket);
  }
  const int p = block.input_index(port);
  if (p < 0) {
    std::string known;
    for (const auto& s : states) known += (known.empty() ? "" : ", ") + s;
    for (const auto& in : block.inputs()) known += (known.empty() ? "" : ", ") + in.name;
    throw std::invalid_argument("trim: block '" + block.name() + "' has no state or input called '" + name +
                                "' (it has: " + known + ")");
  }
  const int width = block.inputs()[p].width;
  if (element < 0) {
    if (width != 1)
      throw std::invalid_argument("trim: input '" + port + "' has width " + std::to_string(width) +
                                  "; fix one element as " + port + "[i]");
    element = 0;
  }
  if (element >= width)
    throw std::invalid_argument("trim: '" + name + "': input '" + port + "' has width " + std::to_string(width));
  int offset = block.num_states();
  for (int i = 0; i < p; ++i) offset += block.inputs()[i].width;
  (void)evaluator;
  return offset + element;
}

struct Problem {
  BlockEvaluator* evaluator = nullptr;
  Eigen::VectorXd z;                  // [x; u], fixed entries already set
  std::vector<int> unknown_indices;   // entries of z that KINSOL solves for
  int num_states = 0;

  Eigen::VectorXd derivatives_at(const double* unknowns) {
    for (size_t k = 0; k < unknown_indices.size(); ++k) z[unknown_indices[k]] = unknowns[k];
    evaluator->set_state(z.head(num_states));
    evaluator->set_inputs(z.tail(z.size() - num_states));
    return evaluator->derivatives();
  }
};

extern "C" int trim_residual(N_Vector unknowns, N_Vector residual, void* user_data) {
  auto* problem = static_cast<Problem*>(user_data);
  try {
    const Eigen::VectorXd f = problem->derivatives_at(N_VGetArrayPointer(unknowns));
    if (!f.allFinite()) return 1;  // recoverable: KINSOL shortens the step
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(residual), f.size()) = f;
    return 0;
  } catch (...) {
    return -1;  // exceptions must not cross into C
  }
}

extern "C" void trim_error_handler(int, const char*, const char* function, char* message, void* user_data) {
  *static_cast<std::string*>(user_data) = std::string(function) + ": " + message;
}


void check(int flag, const char* function) {
  if (flag < 0) throw std::runtime_error(std::string("trim: ") + function + " failed with flag " + std::to_string(flag));
}

}  // namespace

TrimResult trim_block(const Block& block, const std::vector<std::pair<std::string, double>>& fixed,
                      const Eigen::VectorXd& x_guess, const Eigen::VectorXd& u_guess) {
  BlockEvaluator evaluator(block);
  const int n = block.num_states(), m = evaluator.total_input_width();
  if (x_guess.size() != n)
    throw std::invalid_argument("trim: block '" + block.name() + "' has " + std::to_string(n) + " states, got a guess of " +
                                std::to_string(x_guess.size()));
  if (u_guess.size() != m)
    throw std::invalid_argument("trim: block '" + block.name() + "' has " + std::to_string(m) +
                                " inputs in total, got a guess of " + std::to_string(u_guess.size()));
  if (static_cast<int>(fixed.size()) != m)
    throw std::invalid_argument("trim: block '" + block.name() + "' has " + std::to_string(n) + " states and " +
                                std::to_string(m) + " inputs; the " + std::to_string(n) +
                                " equations dx/dt = 0 determine " + std::to_string(n) + " unknowns, so fix exactly " +
                                std::to_string(m) + " of the states and inputs (got " + std::to_string(fixed.size()) +
                                ")");
  Problem problem;
  problem.evaluator = &evaluator;
  problem.num_states = n;
  problem.z.resize(n + m);
  problem.z << x_guess, u_guess;
  std::vector<bool> is_fixed(n + m, false);
  for (const auto& [name, value] : fixed) {
    const int index = variable_index(block, evaluator, name);
    if (is_fixed[index]) throw std::invalid_argument("trim: '" + name + "' is fixed twice");
    if (!std::isfinite(value)) throw std::invalid_argument("trim: the value of '" + name + "' is not finite");
    is_fixed[index] = true;
    problem.z[index] = value;
  }
  for (int i = 0; i < n + m; ++i)
    if (!is_fixed[i]) problem.unknown_indices.push_back(i);

  // Modes are chosen at the starting point and held (the equilibrium of one smooth branch).
  evaluator.set_state(problem.z.head(n));
  evaluator.set_inputs(problem.z.tail(m));
  evaluator.update_modes();

  TrimResult result;
  if (n > 0) {
    SUNContext context = nullptr;
    check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
    std::unique_ptr<_SUNContext, void (*)(_SUNContext*)> context_owner(context, [](_SUNContext* c) { SUNContext_Free(&c); });
    std::unique_ptr<_generic_N_Vector, void (*)(N_Vector)> unknowns(N_VNew_Serial(n, context), N_VDestroy);
    std::unique_ptr<_generic_N_Vector, void (*)(N_Vector)> scale(N_VNew_Serial(n, context), N_VDestroy);
    if (!unknowns || !scale) throw std::runtime_error("trim: out of memory");
    for (int k = 0; k < n; ++k) N_VGetArrayPointer(unknowns.get())[k] = problem.z[problem.unknown_indices[k]];
    N_VConst(1.0, scale.get());
    std::unique_ptr<_generic_SUNMatrix, void (*)(SUNMatrix)> jacobian(SUNDenseMatrix(n, n, context), SUNMatDestroy);
    std::unique_ptr<_generic_SUNLinearSolver, int (*)(SUNLinearSolver)> linear_solver(
        SUNLinSol_Dense(unknowns.get(), jacobian.get(), context), SUNLinSolFree);
    void* memory = KINCreate(context);
    if (!memory) throw std::runtime_error("trim: KINCreate failed");
    std::unique_ptr<void, void (*)(void*)> memory_owner(memory, [](void* p) { KINFree(&p); });
    std::string last_error;
    check(KINSetErrHandlerFn(memory, trim_error_handler, &last_error), "KINSetErrHandlerFn");
    check(KINInit(memory, trim_residual, unknowns.get()), "KINInit");
    check(KINSetUserData(memory, &problem), "KINSetUserData");
    check(KINSetLinearSolver(memory, linear_solver.get(), jacobian.get()), "KINSetLinearSolver");
    check(KINSetMaxSetupCalls(memory, 1), "KINSetMaxSetupCalls");  // a fresh Jacobian every iteration
    check(KINSetNumMaxIters(memory, 200), "KINSetNumMaxIters");
    check(KINSetFuncNormTol(memory, 1e-12), "KINSetFuncNormTol");
    check(KINSetScaledStepTol(memory, 1e-15), "KINSetScaledStepTol");
    const int flag = KINSol(memory, unknowns.get(), KIN_LINESEARCH, scale.get(), scale.get());
    long iterations = 0;
    KINGetNumNonlinSolvIters(memory, &iterations);
    result.iterations = static_cast<int>(iterations);
    const Eigen::VectorXd f = problem.derivatives_at(N_VGetArrayPointer(unknowns.get()));
    result.residual = f.size() ? f.cwiseAbs().maxCoeff() : 0.0;
    // KIN_STEP_LT_STPTOL means the steps became tiny: a solution only if the residual is small.
    const bool solved = flag == KIN_SUCCESS || flag == KIN_INITIAL_GUESS_OK ||
                        (flag == KIN_STEP_LT_STPTOL && result.residual <= 1e-9);
    if (!solved || !std::isfinite(result.residual)) {
      char* flag_name = KINGetReturnFlagName(flag);
      std::string message = "trim: KINSOL did not find an equilibrium of block '" + block.name() + "' (" +
                            (flag_name ? flag_name : "unknown flag") + " after " + std::to_string(iterations) +
                            " iterations, max |dx/dt| = " + std::to_string(result.residual) + ")";
      std::free(flag_name);
      if (!last_error.empty()) message += ": " + last_error;
      message += "; try another starting point (the block's initial state) or other fixed values";
      throw std::runtime_error(message);
    }
  }
  result.x = problem.z.head(n);
  result.u = problem.z.tail(m);
  evaluator.set_state(result.x);
  evaluator.set_inputs(result.u);
  result.y = evaluator.outputs();
  return result;
}

}  // namespace rigflow::control
