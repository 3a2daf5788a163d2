#include "framework/simulator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "framework/fixed_step.h"

namespace rigflow {

// ---------- results ----------

void ResultTable::write(double t, const double* values) {
  times_.push_back(t);
  values_.insert(values_.end(), values, values + labels_.size());
}

int ResultTable::column(const std::string& label) const {
  for (size_t i = 0; i < labels_.size(); ++i)
    if (labels_[i] == label) return static_cast<int>(i);
  return -1;
}

std::vector<double> ResultTable::series(const std::string& label) const {
  const int c = column(label);
  if (c < 0) throw std::out_of_range("no logged column '" + label + "'");
  std::vector<double> s;
  for (int r = 0; r < rows(); ++r) s.push_back(value(r, c));
  return s;
}

std::vector<std::string> column_labels(const CompiledDiagram& compiled) {
  std::vector<std::string> labels;
  for (const auto& logged : compiled.diagram().logged()) {
    const SignalSource& s = logged.source;
    const Block& block = compiled.diagram().block(s.block);
    const std::string base = block.name() + "." + block.outputs()[s.port].name;
    for (int i = 0; i < s.width; ++i) labels.push_back(base + "[" + std::to_string(s.offset + i) + "]");
  }
  return labels;
}

// ---------- CVODE, owned ----------

namespace {

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string text = name ? name : "unknown flag";
  std::free(name);
  return text;
}

void check_flag(int flag, const char* function, double t) {
  if (flag >= 0) return;
  std::ostringstream message;
  message << function << " failed with " << flag_name(flag) << " at t = " << t;
  throw SimulationError(message.str());
}

bool reached(double t, double target) {
  return t >= target - 1e-12 * std::max(1.0, std::abs(target));
}

// "block.port[i] became nan" for the first signal that is not finite, or "".
std::string non_finite_signal(const CompiledDiagram& compiled, const Workspace& ws) {
  for (int b : compiled.evaluation_order()) {
    const Block& block = compiled.diagram().block(b);
    for (size_t p = 0; p < block.outputs().size(); ++p) {
      const double* values = ws.signals.data() + compiled.output_offset(b, static_cast<int>(p));
      for (int i = 0; i < block.outputs()[p].width; ++i) {
        if (std::isfinite(values[i])) continue;
        return block.name() + "." + block.outputs()[p].name + "[" + std::to_string(i) + "] became " +
               (std::isnan(values[i]) ? "nan" : values[i] > 0 ? "inf" : "-inf");
      }
    }
  }
  return "";
}

}  // namespace

class Simulator::Cvode {
 public:
  Cvode(Simulator& sim, double t0) : sim_(sim) {
    const SolverSpec& s = sim.settings_.solver;
    check_flag(SUNContext_Create(nullptr, &context_), "SUNContext_Create", t0);
    const int n = sim.compiled_.num_states();
    // With no continuous state CVODE still drives time (for zero crossings and stop times).
    if (n > 0) {
      y_ = N_VMake_Serial(n, sim.ws_.states.data(), context_);
    } else {
      y_ = N_VNew_Serial(1, context_);
      N_VConst(0.0, y_);
    }
    memory_ = CVodeCreate(s.method == "adams" ? CV_ADAMS : CV_BDF, context_);
    if (!memory_) throw SimulationError("CVodeCreate failed");
    check_flag(CVodeInit(memory_, &Cvode::rhs, t0, y_), "CVodeInit", t0);
    check_flag(CVodeSetUserData(memory_, this), "CVodeSetUserData", t0);
    // CVODE would print its own messages to stderr; every failing flag is reported by us instead.
    check_flag(CVodeSetErrHandlerFn(memory_, &Cvode::silence, nullptr), "CVodeSetErrHandlerFn", t0);
    check_flag(CVodeSStolerances(memory_, s.rtol, s.atol), "CVodeSStolerances", t0);
    check_flag(CVodeSetMaxNumSteps(memory_, s.max_steps), "CVodeSetMaxNumSteps", t0);
    // Zero crossings are seen only where CVODE evaluates them (step ends): a guard that turns
    // true and false again inside one long step would be missed. Steps may pass output times
    // (see advance), so with zero crossings they are bounded by the output interval, as
    // stopping at every output would bound them.
    double max_step = s.max_step;
    if (max_step <= 0 && sim.compiled_.num_zero_crossings() > 0) max_step = sim.settings_.dt_out;
    if (max_step > 0) check_flag(CVodeSetMaxStep(memory_, max_step), "CVodeSetMaxStep", t0);
    if (s.initial_step > 0) check_flag(CVodeSetInitStep(memory_, s.initial_step), "CVodeSetInitStep", t0);
    if (s.method == "adams") {
      nonlinear_ = SUNNonlinSol_FixedPoint(y_, 0, context_);
      check_flag(CVodeSetNonlinearSolver(memory_, nonlinear_), "CVodeSetNonlinearSolver", t0);
    } else {
      const sunindextype size = N_VGetLength(y_);
      matrix_ = SUNDenseMatrix(size, size, context_);
      linear_ = SUNLinSol_Dense(y_, matrix_, context_);
      check_flag(CVodeSetLinearSolver(memory_, linear_, matrix_), "CVodeSetLinearSolver", t0);
    }
    const int roots = sim.compiled_.num_zero_crossings();
    if (roots > 0) check_flag(CVodeRootInit(memory_, roots, &Cvode::roots), "CVodeRootInit", t0);
  }

  ~Cvode() {
    CVodeFree(&memory_);
    if (nonlinear_) SUNNonlinSolFree(nonlinear_);
    if (linear_) SUNLinSolFree(linear_);
    if (matrix_) SUNMatDestroy(matrix_);
    N_VDestroy(y_);
    SUNContext_Free(&context_);
  }

  // Integrates to `target` or the first zero crossing before it; returns the CVODE flag.
  // CVODE never steps past `stop` (a sample hit or the end), but it may step past an output
  // time `target` < `stop` and interpolate there: stopping at every output would cut the steps
  // short at each one (5825 steps instead of 3140 for bench/linear_plant_bench).
  int advance(double target, double stop, double& t) {
    check_flag(CVodeSetStopTime(memory_, stop), "CVodeSetStopTime", t);
    const int flag = CVode(memory_, target, y_, &t, CV_NORMAL);
    if (sim_.compiled_.num_states() > 0) sim_.ws_.frame.states = sim_.ws_.states.data();
    if (flag < 0) {
      std::ostringstream message;
      message << "CVode failed with " << flag_name(flag) << " at t = " << t;
      if (!callback_error_.empty()) message << ": " << callback_error_;
      const std::string bad = non_finite_signal(sim_.compiled_, sim_.ws_);  // before worst_states evaluates
      message << worst_states(t);
      if (!bad.empty()) message << "; at the last state CVODE tried, signal " << bad;
      throw SimulationError(message.str());
    }
    return flag;
  }

  void root_directions(std::vector<int>& directions) {
    directions.assign(sim_.compiled_.num_zero_crossings(), 0);
    check_flag(CVodeGetRootInfo(memory_, directions.data()), "CVodeGetRootInfo", 0);
  }

  void reinitialise(double t) {
    collect(sim_.stats_);  // CVodeReInit zeroes CVODE's counters
    check_flag(CVodeReInit(memory_, t, y_), "CVodeReInit", t);
    ++sim_.stats_.reinitialisations;
  }

  // Adds CVODE's counters since the last (re)initialisation to `stats`.
  void collect(SolverStatistics& stats) {
    long value = 0;
    CVodeGetNumSteps(memory_, &value), stats.steps += value;
    CVodeGetNumRhsEvals(memory_, &value), stats.rhs_evaluations += value;
    CVodeGetNumGEvals(memory_, &value), stats.root_evaluations += value;
    CVodeGetNumErrTestFails(memory_, &value), stats.error_test_failures += value;
    CVodeGetNumNonlinSolvConvFails(memory_, &value), stats.nonlinear_convergence_failures += value;
    if (linear_) CVodeGetNumJacEvals(memory_, &value), stats.jacobian_evaluations += value;
  }

 private:
  static void silence(int, const char*, const char*, char*, void*) {}

  // "; states to blame (largest weighted local error): a.x = 2 (error 0.1, weight 50), ..."
  // for the (up to) three states whose estimated local error times error weight is largest:
  // those that limited the step when CVODE gave up. When the estimates are not finite (the
  // solution diverged), those whose derivative is largest relative to their tolerance.
  std::string worst_states(double t) {
    const int n = sim_.compiled_.num_states();
    if (n == 0) return "";
    N_Vector weights = N_VClone(y_), errors = N_VClone(y_);
    std::ostringstream text;
    if (CVodeGetErrWeights(memory_, weights) == CV_SUCCESS && CVodeGetEstLocalErrors(memory_, errors) == CV_SUCCESS) {
      const double* w = N_VGetArrayPointer(weights);
      const double* e = N_VGetArrayPointer(errors);
      const double* y = N_VGetArrayPointer(y_);
      const bool finite = std::all_of(e, e + n, [](double v) { return std::isfinite(v); });
      const double* rate = sim_.ws_.frame.derivatives;
      if (!finite) try {
          sim_.compiled_.calc_derivatives(sim_.ws_, t);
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
      const std::vector<std::string> labels = sim_.compiled_.state_labels();
      text << "; states to blame (" << (finite ? "largest weighted local error" : "fastest relative to tolerance")
           << "):";
      for (auto it = order.begin(); it != shown; ++it) {
        text << (it == order.begin() ? " " : ", ") << labels[static_cast<size_t>(*it)] << " = " << y[*it] << " (";
        if (finite) text << "error " << e[*it] << ", weight " << w[*it] << ")";
        else text << "derivative " << rate[*it] << ", weight " << w[*it] << ")";
      }
    }
    N_VDestroy(weights);
    N_VDestroy(errors);
    return text.str();
  }

  // C callbacks: exceptions must not cross into CVODE.
  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Cvode*>(user);
    Simulator& sim = self->sim_;
    Frame& frame = sim.ws_.frame;
    double* saved_states = frame.states;
    double* saved_derivatives = frame.derivatives;
    frame.inside_solver = true;  // outputs only logged may be skipped (Context::output_needed)
    try {
      if (sim.compiled_.num_states() > 0) {
        frame.states = N_VGetArrayPointer(y);
        frame.derivatives = N_VGetArrayPointer(ydot);
        sim.compiled_.calc_derivatives(sim.ws_, t);
      } else {
        N_VConst(0.0, ydot);
      }
    } catch (const std::exception& e) {
      self->callback_error_ = e.what();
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

  static int roots(realtype t, N_Vector y, realtype* gout, void* user) {
    auto* self = static_cast<Cvode*>(user);
    Simulator& sim = self->sim_;
    Frame& frame = sim.ws_.frame;
    double* saved_states = frame.states;
    double* saved_zc = frame.zero_crossings;
    frame.inside_solver = true;
    try {
      if (sim.compiled_.num_states() > 0) frame.states = N_VGetArrayPointer(y);
      frame.zero_crossings = gout;
      sim.compiled_.calc_outputs_for_zero_crossings(sim.ws_, t);
      sim.compiled_.calc_zero_crossings(sim.ws_, t);
    } catch (const std::exception& e) {
      self->callback_error_ = e.what();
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

  Simulator& sim_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  void* memory_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_ = nullptr;
  SUNNonlinearSolver nonlinear_ = nullptr;
  std::string callback_error_;
};

// ---------- the simulator ----------

Simulator::Simulator(const CompiledDiagram& compiled, SimulationSpec settings)
    : compiled_(compiled), settings_(std::move(settings)), ws_(compiled.make_workspace()) {
  if (settings_.dt_out <= 0) settings_.dt_out = (settings_.t_end - settings_.t_start) / 1000.0;
  hits_.assign(compiled.sample_times().size(), 0);
  for (const auto& logged : compiled.diagram().logged())
    for (int i = 0; i < logged.source.width; ++i)
      log_offsets_.push_back(compiled.output_offset(logged.source.block, logged.source.port) + logged.source.offset + i);
  row_.resize(log_offsets_.size());
}

Simulator::~Simulator() = default;

void Simulator::run(ResultSink& sink) {
  const std::string& method = settings_.solver.method;
  if (method == "bdf" || method == "adams") {
    run_cvode(sink);
  } else if (method == "rk4" || method == "euler") {
    run_fixed_step(sink);
  } else {
    throw SimulationError("unknown solver method '" + method + "'");
  }
}

double Simulator::next_hit_after(double) const {
  double next = std::numeric_limits<double>::infinity();
  const auto& rates = compiled_.sample_times();
  for (size_t r = 0; r < rates.size(); ++r)
    next = std::min(next, rates[r].offset + static_cast<double>(next_hit_index_[r]) * rates[r].period);
  return next;
}

bool Simulator::process_hits(double t) {
  const auto& rates = compiled_.sample_times();
  bool any = false;
  for (size_t r = 0; r < rates.size(); ++r) {
    const double hit = rates[r].offset + static_cast<double>(next_hit_index_[r]) * rates[r].period;
    hits_[r] = reached(t, hit) ? 1 : 0;
    any = any || hits_[r];
  }
  if (!any) return false;
  compiled_.calc_outputs_at_hits(ws_, t, hits_.data());
  compiled_.update_discrete_states(ws_, hits_.data());
  for (size_t r = 0; r < rates.size(); ++r) next_hit_index_[r] += hits_[r];
  ++stats_.sample_hits;
  compiled_.settle_modes(ws_, t);
  return true;
}

void Simulator::record_crossing(double t, int index, int direction) {
  const auto [block, own] = compiled_.zero_crossing_owner(index);
  fired_.push_back(FiredCrossing{t, block, own, direction});
}

void Simulator::check_finite(double t) const {
  // Fast path (every output row): one pass over the contiguous signal buffer; the name of a
  // bad signal is looked for only when there is one.
  if (ws_.signals.allFinite()) return;
  const std::string bad = non_finite_signal(compiled_, ws_);
  if (bad.empty()) return;
  std::ostringstream message;
  message << "signal " << bad << " at t = " << t;
  throw SimulationError(message.str());
}

void Simulator::write_row(ResultSink& sink, double t) {
  check_finite(t);
  for (size_t i = 0; i < log_offsets_.size(); ++i) row_[i] = ws_.signals[log_offsets_[i]];
  sink.write(t, row_.data());
}

void Simulator::start(ResultSink& sink) {
  compiled_.reset(ws_);
  stats_ = SolverStatistics{};
  event_times_.clear();
  fired_.clear();
  const double t0 = settings_.t_start;
  const auto& rates = compiled_.sample_times();
  next_hit_index_.assign(rates.size(), 0);
  for (size_t r = 0; r < rates.size(); ++r)
    next_hit_index_[r] = static_cast<long>(std::ceil((t0 - rates[r].offset) / rates[r].period - 1e-9));
  compiled_.settle_modes(ws_, t0);
  process_hits(t0);
  sink.begin(column_labels(compiled_));
  write_row(sink, t0);
}

void Simulator::run_cvode(ResultSink& sink) {
  start(sink);
  const double t0 = settings_.t_start, t_end = settings_.t_end, dt_out = settings_.dt_out;
  Cvode cvode(*this, t0);
  std::vector<int> directions;
  long out_index = 1;
  double t = t0;
  try {
    while (!reached(t, t_end)) {
      const double t_out = std::min(t0 + static_cast<double>(out_index) * dt_out, t_end);
      const double stop = std::min(t_end, next_hit_after(t));
      const double target = std::min(t_out, stop);
      const int flag = cvode.advance(target, stop, t);
      if (flag == CV_ROOT_RETURN) {
        cvode.root_directions(directions);
        compiled_.calc_outputs(ws_, t);
        for (size_t i = 0; i < directions.size(); ++i)
          if (directions[i] != 0) {
            compiled_.on_zero_crossing(ws_, static_cast<int>(i), directions[i]);
            record_crossing(t, static_cast<int>(i), directions[i]);
          }
        compiled_.settle_modes(ws_, t);
        event_times_.push_back(t);
        ++stats_.events;
        check_finite(t);  // a NaN at an event must not wait for the next output row
        if (!reached(t, target)) {
          cvode.reinitialise(t);
          continue;
        }
        t = target;
      }
      if (process_hits(t)) {
        cvode.reinitialise(t);
      } else if (flag == CV_ROOT_RETURN) {
        cvode.reinitialise(t);
      } else {
        compiled_.calc_outputs(ws_, t);
      }
      if (reached(t, t_out)) {
        write_row(sink, t);
        ++out_index;
      } else {
        check_finite(t);  // a sample hit
      }
    }
  } catch (...) {
    cvode.collect(stats_);
    sink.end();
    throw;
  }
  cvode.collect(stats_);
  sink.end();
}

void Simulator::run_fixed_step(ResultSink& sink) {
  start(sink);
  const double t0 = settings_.t_start, t_end = settings_.t_end, dt_out = settings_.dt_out;
  FixedStepIntegrator integrator(compiled_, settings_.solver.method == "rk4" ? FixedStepMethod::kRk4
                                                                             : FixedStepMethod::kEuler);
  StepEndCrossings crossings(compiled_);
  const double h = settings_.solver.step;
  crossings.remember(ws_, t0);
  long out_index = 1, grid_index = 1;
  double t = t0;
  try {
    while (!reached(t, t_end)) {
      const double t_out = std::min(t0 + static_cast<double>(out_index) * dt_out, t_end);
      // Steps end on the grid t0 + k h, computed from k as the real-time loop computes its tick
      // times (so `rigflow rt` with period h gives the same bits), and at output times and
      // sample hits between grid points. A time within rounding of a grid point is that point.
      const double t_grid = t0 + static_cast<double>(grid_index) * h;
      double target = std::min({t_out, next_hit_after(t), t_grid});
      if (reached(target, t_grid)) target = t_grid;
      else if (reached(target, t_out)) target = t_out;
      integrator.step(ws_, t, target - t);
      t = target;
      if (reached(t, t_grid)) ++grid_index;
      ++stats_.steps;
      stats_.rhs_evaluations += settings_.solver.method == "rk4" ? 4 : 1;
      compiled_.calc_outputs(ws_, t);
      // Zero crossings are detected at step ends, not located: the price of a fixed step.
      if (crossings.fire(ws_, t) > 0) {
        for (int i = 0; i < compiled_.num_zero_crossings(); ++i)
          if (crossings.direction(i) != 0) record_crossing(t, i, crossings.direction(i));
        event_times_.push_back(t);
        ++stats_.events;
      }
      process_hits(t);
      crossings.remember(ws_, t);
      if (reached(t, t_out)) {
        write_row(sink, t);
        ++out_index;
      } else {
        check_finite(t);  // every step
      }
    }
  } catch (...) {
    sink.end();
    throw;
  }
  sink.end();
}

}  // namespace rigflow
