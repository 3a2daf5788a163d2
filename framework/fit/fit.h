// A whole fit: the solve in two passes (first with each signal weighted by its spread in the
// data, then reweighted by its residual RMS, so each counts by its own noise level), then the
// statistics of the estimates. fit_report.h prints and writes it.
#pragma once

#include <vector>

#include "framework/fit/fit_problem.h"
#include "framework/fit/fit_solver.h"
#include "framework/fit/fit_statistics.h"

namespace rigflow::fit {

struct FitOutcome {
  SolveResult solve;  // of the last pass
  FitStatistics statistics;  // only if it converged
  std::vector<std::vector<double>> rms_before, rms_after;  // per experiment and output, unweighted
  double seconds = 0;  // wall time
};

FitOutcome run_fit(FitProblem& problem, const SolveSettings& settings);

}  // namespace rigflow::fit
