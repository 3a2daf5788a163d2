#include "framework/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "framework/cvode_integrator.h"
#include "framework/fixed_step.h"
#include "framework/non_finite.h"

namespace rigflow {

// ---------- results ----------

void ResultTable::begin(const std::vector<std::string>& labels) {
  labels_ = labels;
  // Room for the expected rows, so that writing a row does not copy the table; a long run's
  // table still grows as it must (at most 2^22 values, 32 MB, are set aside ahead).
  constexpr long kMostValuesAhead = 1L << 22;
  const long columns = std::max<long>(1, static_cast<long>(labels.size()));
  const long rows = std::clamp(expected_rows_, 0L, kMostValuesAhead / columns);
  times_.reserve(static_cast<size_t>(rows));
  values_.reserve(static_cast<size_t>(rows * columns));
}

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

namespace {

bool reached(double t, double target) {
  return t >= target - 1e-12 * std::max(1.0, std::abs(target));
}

}  // namespace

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

void Simulator::set_initial_state(int block, const Eigen::VectorXd& x0) {
  const Block& b = compiled_.diagram().block(block);
  if (x0.size() != b.num_states())
    throw std::invalid_argument("initial state of '" + b.name() + "' needs " + std::to_string(b.num_states()) +
                                " values, got " + std::to_string(x0.size()));
  const std::string problem = b.initial_state_problem(x0);
  if (!problem.empty()) throw std::invalid_argument("initial state of '" + b.name() + "': " + problem);
  ws_.initial_states.segment(compiled_.state_offset(block), x0.size()) = x0;
}

void Simulator::run(ResultSink& sink) {
  if (is_variable_step(settings_.solver.method)) {
    run_cvode(sink);
  } else {
    run_fixed_step(sink);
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

void Simulator::remember_before_event() {
  modes_before_event_ = ws_.modes;
  states_before_event_ = ws_.states;
  discrete_states_before_event_ = ws_.discrete_states;
}

bool Simulator::event_changed_something() const {
  return modes_before_event_ != ws_.modes || states_before_event_ != ws_.states ||
         discrete_states_before_event_ != ws_.discrete_states;
}

void Simulator::record_crossing(double t, int index, int direction) {
  const auto [block, own] = compiled_.zero_crossing_owner(index);
  fired_.push_back(FiredCrossing{t, block, own, direction});
}

void Simulator::check_finite(double t) const {
  // Fast path (every output row): one pass over the contiguous signal buffer; the name of a
  // bad signal is looked for only when there is one.
  // x * 0 is 0 for a finite x and NaN for an infinite or NaN one, so the sum is finite exactly
  // when every signal is; Eigen's sum is vectorised, where allFinite makes two passes.
  if (std::isfinite((ws_.signals.array() * 0.0).sum())) return;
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
  compiled_.accept_step(ws_, t0);
  const double span = (settings_.t_end - t0) / settings_.dt_out;  // output rows after the first
  if (std::isfinite(span) && span >= 0 && span < 1e12) sink.expect_rows(static_cast<long>(std::ceil(span)) + 1);
  sink.begin(column_labels(compiled_));
  write_row(sink, t0);
}

void Simulator::run_cvode(ResultSink& sink) {
  start(sink);
  const double t0 = settings_.t_start, t_end = settings_.t_end, dt_out = settings_.dt_out;
  CvodeIntegrator cvode(compiled_, ws_, settings_.solver, dt_out, t0);
  std::vector<int> directions;
  long out_index = 1;
  double t = t0;
  try {
    while (!reached(t, t_end)) {
      const double t_out = std::min(t0 + static_cast<double>(out_index) * dt_out, t_end);
      const double stop = std::min(t_end, next_hit_after(t));
      const double target = std::min(t_out, stop);
      const bool crossed = cvode.advance(target, stop, t);
      if (crossed) {
        cvode.root_directions(directions);
        compiled_.calc_outputs(ws_, t);
        compiled_.accept_step(ws_, t);  // the values before the event (a jump keeps both)
        remember_before_event();
        for (size_t i = 0; i < directions.size(); ++i)
          if (directions[i] != 0) compiled_.on_zero_crossing(ws_, static_cast<int>(i), directions[i]);
        compiled_.settle_modes(ws_, t);
        compiled_.accept_step(ws_, t);
        if (event_changed_something()) {
          for (size_t i = 0; i < directions.size(); ++i)
            if (directions[i] != 0) record_crossing(t, static_cast<int>(i), directions[i]);
          event_times_.push_back(t);
          ++stats_.events;
        }
        check_finite(t);  // a NaN at an event must not wait for the next output row
        if (!reached(t, target)) {
          cvode.reinitialise(t, stats_);
          continue;
        }
        t = target;
      }
      if (process_hits(t)) {
        cvode.reinitialise(t, stats_);
      } else if (crossed) {
        cvode.reinitialise(t, stats_);
      } else {
        compiled_.calc_outputs(ws_, t);
      }
      compiled_.accept_step(ws_, t);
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
  FixedStepIntegrator integrator(compiled_, settings_.solver.method == SolverMethod::kRk4 ? FixedStepMethod::kRk4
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
      stats_.rhs_evaluations += settings_.solver.method == SolverMethod::kRk4 ? 4 : 1;
      compiled_.calc_outputs(ws_, t);
      // Zero crossings are detected at step ends, not located: the price of a fixed step.
      // The copy is taken only where a crossing can fire: it would cost every step otherwise.
      const bool can_cross = compiled_.num_zero_crossings() > 0;
      if (can_cross) remember_before_event();
      if (can_cross && crossings.fire(ws_, t) > 0 && event_changed_something()) {
        for (int i = 0; i < compiled_.num_zero_crossings(); ++i)
          if (crossings.direction(i) != 0) record_crossing(t, i, crossings.direction(i));
        event_times_.push_back(t);
        ++stats_.events;
      }
      process_hits(t);
      compiled_.accept_step(ws_, t);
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
