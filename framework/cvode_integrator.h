// Variable-step integration of a compiled diagram's continuous state under SUNDIALS CVODE (BDF
// with a dense Newton solver, or Adams with fixed-point iteration), with root-finding for zero
// crossings. A peer of fixed_step.h: the Simulator owns the loop over outputs and sample hits.
#pragma once

#include <memory>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/diagram_spec.h"

namespace rigflow {

struct SolverStatistics;

class CvodeIntegrator {
 public:
  // Integrates ws.states in place from t0. With zero crossings and no max_step, steps are
  // bounded by dt_out (see the constructor). Throws SimulationError if CVODE cannot start.
  CvodeIntegrator(const CompiledDiagram& compiled, Workspace& ws, const SolverSpec& solver, double dt_out,
                  double t0);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // Integrates to `target` or to the first zero crossing before it, never past `stop`; sets t
  // to where it got. Returns true if it stopped at a zero crossing. Throws SimulationError with
  // the states to blame when CVODE fails.
  bool advance(double target, double stop, double& t);
  // After a crossing: +1 / -1 for each zero crossing that rose / fell, 0 for the others.
  void root_directions(std::vector<int>& directions);
  // Restarts from ws.states at t (after an event or a sample hit changed the right-hand side).
  // CVODE zeroes its counters here, so they are added to `stats` first.
  void reinitialise(double t, SolverStatistics& stats);
  // Adds CVODE's counters since the last (re)initialisation to `stats`.
  void collect(SolverStatistics& stats);

 private:
  bool advance_step_by_step(double target, double& t);
  void set_stop_time(double stop, double t);
  void fail_if_negative(int flag, double t);  // throws SimulationError for a failed CVode call
  struct Solver;  // the SUNDIALS objects; their headers stay out of this one
  std::unique_ptr<Solver> solver_;
};

}  // namespace rigflow
