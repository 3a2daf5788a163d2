// Offline simulation of a compiled diagram: CVODE (BDF or Adams) with root-finding for zero
// crossings and stop times at discrete sample hits, or fixed-step RK4 / forward Euler.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/diagram_spec.h"

namespace rigflow {

struct SolverStatistics {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long root_evaluations = 0;
  long events = 0;         // zero crossings that fired
  long sample_hits = 0;    // discrete sample instants processed
  long reinitialisations = 0;
  long error_test_failures = 0;
  long nonlinear_convergence_failures = 0;
  // BDF's linear solver: what ran and why (framework/linear_solver.h), the right-hand sides its
  // Jacobians cost, and for sparse the pattern's nonzeros and column groups (0 otherwise).
  std::string linear_solver;
  long jacobian_rhs_evaluations = 0;
  long jacobian_nonzeros = 0;
  int jacobian_column_groups = 0;
};

// Receives the logged signals at every output time.
class ResultSink {
 public:
  virtual ~ResultSink() = default;
  virtual void begin(const std::vector<std::string>& column_labels) = 0;  // without "t"
  // How many rows the run expects to write (a hint, called before begin).
  virtual void expect_rows(long /*rows*/) {}
  virtual void write(double t, const double* values) = 0;
  virtual void end() {}
};

// Keeps every row in memory (for tests and analysis).
class ResultTable : public ResultSink {
 public:
  void expect_rows(long rows) override { expected_rows_ = rows; }
  void begin(const std::vector<std::string>& labels) override;
  void write(double t, const double* values) override;

  const std::vector<std::string>& labels() const { return labels_; }
  const std::vector<double>& times() const { return times_; }
  int rows() const { return static_cast<int>(times_.size()); }
  int column(const std::string& label) const;  // -1 if none
  double value(int row, int column) const { return values_[row * labels_.size() + column]; }
  std::vector<double> series(const std::string& label) const;

 private:
  std::vector<std::string> labels_;
  std::vector<double> times_;
  std::vector<double> values_;
  long expected_rows_ = 0;
};

// "block.port" expands to "block.port[0]", "block.port[1]", ... for every element.
std::vector<std::string> column_labels(const CompiledDiagram& compiled);

class Simulator {
 public:
  Simulator(const CompiledDiagram& compiled, SimulationSpec settings);
  ~Simulator();

  // Runs from t_start to t_end, sending each output row to `sink`. Throws SimulationError.
  void run(ResultSink& sink);
  // The initial continuous state of block `block` for the runs that follow (a sweep run's own;
  // the compiled diagram is not touched). Throws std::invalid_argument for the wrong size.
  void set_initial_state(int block, const Eigen::VectorXd& x0);
  // The state of the diagram at the end of the run.
  const Workspace& workspace() const { return ws_; }
  const SolverStatistics& statistics() const { return stats_; }
  // Times at which zero crossings fired during the run.
  const std::vector<double>& event_times() const { return event_times_; }
  // Which zero crossings fired, in order (one entry per crossing; an event may fire several).
  struct FiredCrossing {
    double t;
    int block;      // index in the compiled diagram
    int crossing;   // the block's own zero-crossing index
    int direction;  // +1 rising, -1 falling
  };
  const std::vector<FiredCrossing>& fired_crossings() const { return fired_; }

 private:
  void run_cvode(ResultSink& sink);
  void run_fixed_step(ResultSink& sink);
  void start(ResultSink& sink);
  void write_row(ResultSink& sink, double t);
  bool process_hits(double t);  // returns true if any rate had a hit at t
  double next_hit_after(double t) const;
  void advance_hit_counters(double t);
  void check_finite(double t) const;
  void record_crossing(double t, int index, int direction);
  // A located crossing after which the block changed no mode and no state (it decided that its
  // branch stays, as friction does for the crossing back at a break-away) is no event: it is
  // neither recorded nor counted. These copy what an event may change, before it.
  void remember_before_event();
  bool event_changed_something() const;

  const CompiledDiagram& compiled_;
  SimulationSpec settings_;
  Workspace ws_;
  SolverStatistics stats_;
  std::vector<double> event_times_;
  std::vector<FiredCrossing> fired_;
  Eigen::VectorXi modes_before_event_;
  Eigen::VectorXd states_before_event_, discrete_states_before_event_;
  std::vector<long> next_hit_index_;  // per sample time
  std::vector<unsigned char> hits_;
  std::vector<double> row_;
  std::vector<int> log_offsets_;  // one per logged element
};

}  // namespace rigflow
