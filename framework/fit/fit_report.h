// What `rigflow fit` prints and writes: the report (estimates, standard errors, 95 % intervals,
// correlations, residual RMS per signal before and after) and the overlay of fitted values.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "framework/fit/fit.h"

namespace rigflow::fit {

// Above this |correlation| the report notes that two estimates are hard to tell apart.
inline constexpr double kStrongCorrelation = 0.95;

// The report: what was fitted, how the solve ended, the estimates (or the last iterate), the
// correlations and the residual RMS of each compared signal before and after.
void print_report(std::ostream& out, const FitProblem& problem, const FitOutcome& outcome);
// "plant.Jm and plant.Kt cannot be told apart from this data (correlation -1.000)"; "" if none.
std::string indistinct_message(const FitProblem& problem, const FitStatistics& statistics);
// A YAML overlay: `block.param: value` per fitted parameter (%.17g), with a comment header.
void write_overlay(const std::string& path, const FitProblem& problem, const FitOutcome& outcome,
                   const std::vector<std::string>& comment);

// A CSV of measured against modelled, before and after: per experiment and row, each compared
// output's logged value and the model's at `start` and at `estimate` (empty where not compared).
void write_comparison(const std::string& path, const FitProblem& problem, const Eigen::VectorXd& start,
                      const Eigen::VectorXd& estimate);

}  // namespace rigflow::fit
