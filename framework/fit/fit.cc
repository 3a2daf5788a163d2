#include "framework/fit/fit.h"

#include <chrono>
#include <cmath>

namespace rigflow::fit {

FitOutcome run_fit(FitProblem& problem, const SolveSettings& settings) {
  const auto begin = std::chrono::steady_clock::now();
  FitOutcome out;
  const Eigen::VectorXd start = problem.start();
  out.rms_before = problem.rms(start);
  // Pass 1: each signal weighted by its spread in the data.
  std::vector<std::vector<double>> spread;
  for (const auto& x : problem.experiments()) {
    std::vector<double> s;
    for (const auto& o : x.outputs) {
      const auto& c = x.data->columns[o.column];
      double mean = 0, square = 0;
      for (const double v : c) mean += v / c.size();
      for (const double v : c) square += (v - mean) * (v - mean) / c.size();
      s.push_back(std::sqrt(square));
    }
    spread.push_back(s);
  }
  problem.set_weights(spread);
  out.solve = solve(problem, start, settings);
  if (out.solve.converged) {
    // Pass 2: each signal weighted by its residual RMS, its noise level.
    problem.set_weights(problem.rms(out.solve.z));
    const SolveResult first = out.solve;
    out.solve = solve(problem, first.z, settings);
    out.solve.iterations += first.iterations;
    out.solve.evaluations += first.evaluations;
    out.solve.jacobians += first.jacobians;
  }
  out.rms_after = problem.rms(out.solve.z);
  if (out.solve.converged) out.statistics = fit_statistics(problem, out.solve.z);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return out;
}

}  // namespace rigflow::fit
