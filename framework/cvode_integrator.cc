#include "framework/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>

#include "framework/cvode_linear_solver.h"
#include "framework/error.h"
#include "framework/hot.h"
#include "framework/non_finite.h"
#include "framework/simulator.h"

namespace rigflow {

namespace {

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string text = name ? name : "unknown flag";
  std::free(name);
  return text;
}

// The data of a serial vector (every vector here is one). NV_DATA_S reads it in place, where
// N_VGetArrayPointer is a call into the library through the vector's operation table: twice
// per right-hand side and once per root function, thousands of times a second.
inline double* serial_data(N_Vector v) { return NV_DATA_S(v); }

void check_flag(int flag, const char* function, double t) {
  if (flag >= 0) return;
  std::ostringstream message;
  message << function << " failed with " << flag_name(flag) << " at t = " << t;
  throw SimulationError(message.str());
}

}  // namespace

struct CvodeIntegrator::Solver {
  Solver(const CompiledDiagram& diagram, Workspace& workspace) : compiled(diagram), ws(workspace) {}
  ~Solver() {
    if (memory) CVodeFree(&memory);
    if (nonlinear) SUNNonlinSolFree(nonlinear);
    linear.reset();
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }

  std::string worst_states(double t);
  static void silence(int, const char*, const char*, char*, void*) {}
  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* user);
  static int roots(realtype t, N_Vector y, realtype* gout, void* user);
  static int jacobian(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1, N_Vector tmp2,
                      N_Vector tmp3);

  const CompiledDiagram& compiled;
  Workspace& ws;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  void* memory = nullptr;
  std::unique_ptr<CvodeLinearSolver> linear;  // BDF only
  SUNNonlinearSolver nonlinear = nullptr;
  std::string callback_error;
  long jacobian_rhs_collected = 0;  // of linear->own_rhs_evaluations(), already in the statistics
  double stop_time = 0.0;           // the last one given to CVodeSetStopTime, while stop_time_set
  bool stop_time_set = false;
};

CvodeIntegrator::CvodeIntegrator(const CompiledDiagram& compiled, Workspace& ws, const SolverSpec& s,
                                 double dt_out, double t0)
    : solver_(std::make_unique<Solver>(compiled, ws)) {
  Solver& v = *solver_;
  check_flag(SUNContext_Create(nullptr, &v.context), "SUNContext_Create", t0);
  const int n = compiled.num_states();
  // With no continuous state CVODE still drives time (for zero crossings and stop times).
  if (n > 0) {
    v.y = N_VMake_Serial(n, ws.states.data(), v.context);
  } else {
    v.y = N_VNew_Serial(1, v.context);
    N_VConst(0.0, v.y);
  }
  v.memory = CVodeCreate(s.method == SolverMethod::kAdams ? CV_ADAMS : CV_BDF, v.context);
  if (!v.memory) throw SimulationError("CVodeCreate failed");
  check_flag(CVodeInit(v.memory, &Solver::rhs, t0, v.y), "CVodeInit", t0);
  check_flag(CVodeSetUserData(v.memory, &v), "CVodeSetUserData", t0);
  // CVODE would print its own messages to stderr; every failing flag is reported by us instead.
  check_flag(CVodeSetErrHandlerFn(v.memory, &Solver::silence, nullptr), "CVodeSetErrHandlerFn", t0);
  check_flag(CVodeSStolerances(v.memory, s.rtol, s.atol), "CVodeSStolerances", t0);
  check_flag(CVodeSetMaxNumSteps(v.memory, s.max_steps), "CVodeSetMaxNumSteps", t0);
  // Zero crossings are seen only where CVODE evaluates them (step ends): a guard that turns
  // true and false again inside one long step would be missed. Steps may pass output times
  // (see advance), so with zero crossings they are bounded by the output interval, as
  // stopping at every output would bound them.
  double max_step = s.max_step;
  if (max_step <= 0 && compiled.num_zero_crossings() > 0) max_step = dt_out;
  // A delay reads the past at most longest_step() back: a longer step would need values that
  // are not recorded yet (the method of steps for delay equations).
  if (std::isfinite(compiled.longest_step()) && (max_step <= 0 || compiled.longest_step() < max_step))
    max_step = compiled.longest_step();
  if (max_step > 0) check_flag(CVodeSetMaxStep(v.memory, max_step), "CVodeSetMaxStep", t0);
  if (s.initial_step > 0) check_flag(CVodeSetInitStep(v.memory, s.initial_step), "CVodeSetInitStep", t0);
  if (s.method == SolverMethod::kAdams) {
    v.nonlinear = SUNNonlinSol_FixedPoint(v.y, 0, v.context);
    check_flag(CVodeSetNonlinearSolver(v.memory, v.nonlinear), "CVodeSetNonlinearSolver", t0);
  } else {
    v.linear = std::make_unique<CvodeLinearSolver>(v.memory, v.y, v.context, compiled, ws, s, &Solver::rhs, &v,
                                                   &Solver::jacobian);
  }
  const int roots = compiled.num_zero_crossings();
  if (roots > 0) check_flag(CVodeRootInit(v.memory, roots, &Solver::roots), "CVodeRootInit", t0);
}

CvodeIntegrator::~CvodeIntegrator() = default;

// CVODE may step past an output time `target` < `stop` and interpolate there: stopping at every
// output would cut the steps short at each one (5825 steps instead of 3140 for
// bench/linear_plant_bench).
bool CvodeIntegrator::advance(double target, double stop, double& t) {
  Solver& v = *solver_;
  set_stop_time(stop, t);
  if (v.compiled.has_step_observers()) return advance_step_by_step(target, t);
  const int flag = CVode(v.memory, target, v.y, &t, CV_NORMAL);
  if (v.compiled.num_states() > 0) v.ws.frame.states = v.ws.states.data();
  if (flag == CV_TSTOP_RETURN) v.stop_time_set = false;
  fail_if_negative(flag, t);
  return flag == CV_ROOT_RETURN;
}

// The stop time usually stays t_end or the next sample hit for many outputs: it is handed to
// CVODE only when it changes, after CVODE reached it, and after a reinitialisation (the output
// loop calls advance once per output row).
void CvodeIntegrator::set_stop_time(double stop, double t) {
  Solver& v = *solver_;
  if (v.stop_time_set && v.stop_time == stop) return;
  check_flag(CVodeSetStopTime(v.memory, stop), "CVodeSetStopTime", t);
  v.stop_time = stop;
  v.stop_time_set = true;
}

// One CVODE step at a time, so that every accepted step reaches the step observers with the
// outputs at its end. A step may end past `target`; the state at `target` is then CVODE's
// interpolant, and a later call whose target lies within that step takes no new one.
bool CvodeIntegrator::advance_step_by_step(double target, double& t) {
  Solver& v = *solver_;
  double reached = 0.0;
  check_flag(CVodeGetCurrentTime(v.memory, &reached), "CVodeGetCurrentTime", t);
  while (reached < target) {
    const int flag = CVode(v.memory, target, v.y, &t, CV_ONE_STEP);
    if (v.compiled.num_states() > 0) v.ws.frame.states = v.ws.states.data();
    if (flag == CV_TSTOP_RETURN) v.stop_time_set = false;
    fail_if_negative(flag, t);
    if (flag == CV_ROOT_RETURN) return true;
    reached = t;
    v.compiled.calc_outputs(v.ws, t);
    v.compiled.accept_step(v.ws, t);
    if (flag == CV_TSTOP_RETURN) break;
  }
  if (t != target) {  // the last step ended past it, in this call or an earlier one
    check_flag(CVodeGetDky(v.memory, target, 0, v.y), "CVodeGetDky", target);
    t = target;
  }
  return false;
}

void CvodeIntegrator::fail_if_negative(int flag, double t) {
  Solver& v = *solver_;
  if (flag < 0) {
    std::ostringstream message;
    message << "CVode failed with " << flag_name(flag) << " at t = " << t;
    if (!v.callback_error.empty()) message << ": " << v.callback_error;
    const std::string bad = non_finite_signal(v.compiled, v.ws);  // before worst_states evaluates
    message << v.worst_states(t);
    if (!bad.empty()) message << "; at the last state CVODE tried, signal " << bad;
    throw SimulationError(message.str());
  }
}

void CvodeIntegrator::root_directions(std::vector<int>& directions) {
  directions.assign(solver_->compiled.num_zero_crossings(), 0);
  check_flag(CVodeGetRootInfo(solver_->memory, directions.data()), "CVodeGetRootInfo", 0);
}

void CvodeIntegrator::reinitialise(double t, SolverStatistics& stats) {
  collect(stats);  // CVodeReInit zeroes CVODE's counters
  check_flag(CVodeReInit(solver_->memory, t, solver_->y), "CVodeReInit", t);
  solver_->stop_time_set = false;  // set again before the next step, whatever CVodeReInit kept
  ++stats.reinitialisations;
}

void CvodeIntegrator::collect(SolverStatistics& stats) {
  void* memory = solver_->memory;
  long value = 0;
  CVodeGetNumSteps(memory, &value), stats.steps += value;
  CVodeGetNumRhsEvals(memory, &value), stats.rhs_evaluations += value;
  CVodeGetNumGEvals(memory, &value), stats.root_evaluations += value;
  CVodeGetNumErrTestFails(memory, &value), stats.error_test_failures += value;
  CVodeGetNumNonlinSolvConvFails(memory, &value), stats.nonlinear_convergence_failures += value;
  if (solver_->linear) {
    CVodeGetNumJacEvals(memory, &value), stats.jacobian_evaluations += value;
    CVodeGetNumLinRhsEvals(memory, &value), stats.jacobian_rhs_evaluations += value;
    // Ours count from construction, not from the last reinitialisation: only what is new is added.
    const CvodeLinearSolver& linear = *solver_->linear;
    stats.linear_solver = linear.choice().reason;
    stats.jacobian_nonzeros = linear.jacobian_nonzeros();
    stats.jacobian_column_groups = linear.column_groups();
    stats.jacobian_rhs_evaluations += linear.own_rhs_evaluations() - solver_->jacobian_rhs_collected;
    solver_->jacobian_rhs_collected = linear.own_rhs_evaluations();
  }
}

// "; states to blame (largest weighted local error): a.x = 2 (error 0.1, weight 50), ..."
// for the (up to) three states whose estimated local error times error weight is largest:
// those that limited the step when CVODE gave up. When the estimates are not finite (the
// solution diverged), those whose derivative is largest relative to their tolerance.
std::string CvodeIntegrator::Solver::worst_states(double t) {
  const int n = compiled.num_states();
  if (n == 0) return "";
  N_Vector weights = N_VClone(y), errors = N_VClone(y);
  std::ostringstream text;
  if (CVodeGetErrWeights(memory, weights) == CV_SUCCESS && CVodeGetEstLocalErrors(memory, errors) == CV_SUCCESS) {
    const double* w = N_VGetArrayPointer(weights);
    const double* e = N_VGetArrayPointer(errors);
    const double* state = N_VGetArrayPointer(y);
    const bool finite = std::all_of(e, e + n, [](double value) { return std::isfinite(value); });
    const double* rate = ws.frame.derivatives;
    if (!finite) try {
        compiled.calc_derivatives(ws, t);
      } catch (const std::exception&) {
      }
    const auto score = [&](int i) {
      const double s = std::abs((finite ? e[i] : rate[i]) * w[i]);
      return std::isnan(s) ? std::numeric_limits<double>::infinity() : s;
    };
    std::vector<int> order(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
    const auto shown = order.begin() + std::min(n, 3);
    std::partial_sort(order.begin(), shown, order.end(), [&](int a, int b) { return score(a) > score(b); });
    const std::vector<std::string> labels = compiled.state_labels();
    text << "; states to blame (" << (finite ? "largest weighted local error" : "fastest relative to tolerance")
         << "):";
    for (auto it = order.begin(); it != shown; ++it) {
      text << (it == order.begin() ? " " : ", ") << labels[static_cast<size_t>(*it)] << " = " << state[*it] << " (";
      if (finite) text << "error " << e[*it] << ", weight " << w[*it] << ")";
      else text << "derivative " << rate[*it] << ", weight " << w[*it] << ")";
    }
  }
  N_VDestroy(weights);
  N_VDestroy(errors);
  return text.str();
}

// C callbacks: exceptions must not cross into CVODE.
RIGFLOW_HOT int CvodeIntegrator::Solver::rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* self = static_cast<Solver*>(user);
  Frame& frame = self->ws.frame;
  double* saved_states = frame.states;
  double* saved_derivatives = frame.derivatives;
  frame.inside_solver = true;  // outputs only logged may be skipped (Context::output_needed)
  try {
    if (self->compiled.num_states() > 0) {
      frame.states = serial_data(y);
      frame.derivatives = serial_data(ydot);
      self->compiled.calc_derivatives(self->ws, t);
    } else {
      N_VConst(0.0, ydot);
    }
  } catch (const std::exception& e) {
    self->callback_error = e.what();
    frame.states = saved_states;
    frame.derivatives = saved_derivatives;
    frame.inside_solver = false;
    return -1;
  }
  frame.states = saved_states;
  frame.derivatives = saved_derivatives;
  frame.inside_solver = false;
  return 0;
}

int CvodeIntegrator::Solver::jacobian(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1,
                                      N_Vector tmp2, N_Vector) {
  return static_cast<Solver*>(user)->linear->fill_jacobian(t, y, fy, J, tmp1, tmp2);
}

RIGFLOW_HOT int CvodeIntegrator::Solver::roots(realtype t, N_Vector y, realtype* gout, void* user) {
  auto* self = static_cast<Solver*>(user);
  Frame& frame = self->ws.frame;
  double* saved_states = frame.states;
  double* saved_zc = frame.zero_crossings;
  frame.inside_solver = true;
  try {
    if (self->compiled.num_states() > 0) frame.states = serial_data(y);
    frame.zero_crossings = gout;
    self->compiled.calc_outputs_for_zero_crossings(self->ws, t);
    self->compiled.calc_zero_crossings(self->ws, t);
  } catch (const std::exception& e) {
    self->callback_error = e.what();
    frame.states = saved_states;
    frame.zero_crossings = saved_zc;
    frame.inside_solver = false;
    return -1;
  }
  frame.states = saved_states;
  frame.zero_crossings = saved_zc;
  frame.inside_solver = false;
  return 0;
}

}  // namespace rigflow
