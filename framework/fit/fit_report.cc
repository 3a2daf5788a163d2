#include "framework/fit/fit_report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "framework/error.h"

namespace rigflow::fit {

namespace {

std::string report_number(double value, int digits = 6) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.*g", digits, value);
  return text;
}

std::string report_pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

}  // namespace

void print_report(std::ostream& out, const FitProblem& problem, const FitOutcome& outcome) {
  const auto& params = problem.parameters();
  const SolveResult& solve = outcome.solve;
  out << "fit: " << params.size() << " parameter" << (params.size() == 1 ? "" : "s") << ", "
      << problem.experiments().size() << " experiment" << (problem.experiments().size() == 1 ? "" : "s") << ", "
      << problem.num_residuals() << " residuals, " << problem.num_segments() << " segment"
      << (problem.num_segments() == 1 ? "" : "s")
      << (problem.states_estimated() ? " (each segment's initial state estimated too)" : "") << "\n";
  out << "fit: " << (solve.converged ? "converged" : "did not converge") << " after " << solve.iterations
      << " iterations (" << solve.evaluations << " evaluations, " << solve.jacobians << " Jacobians, " << report_number(outcome.seconds, 3)
      << " s): " << solve.reason << "\n";
  std::size_t width = 10;
  for (const auto& p : params) width = std::max(width, p.key.size() + 2);
  const Eigen::VectorXd values = problem.values(solve.z);
  if (!solve.converged) {
    out << report_pad("parameter", width) << report_pad("start", 14) << "last iterate\n";
    for (std::size_t i = 0; i < params.size(); ++i)
      out << report_pad(params[i].key, width) << report_pad(report_number(params[i].start), 14) << report_number(values[static_cast<int>(i)], 10) << "\n";
  } else {
    const FitStatistics& s = outcome.statistics;
    out << report_pad("parameter", width) << report_pad("start", 14) << report_pad("estimate", 14) << report_pad("std error", 12)
        << "95 % interval\n";
    for (std::size_t i = 0; i < params.size(); ++i) {
      const int k = static_cast<int>(i);
      const bool at_bound = values[k] <= params[i].lower || values[k] >= params[i].upper;
      out << report_pad(params[i].key, width) << report_pad(report_number(params[i].start), 14) << report_pad(report_number(s.values[k], 8), 14)
          << report_pad(report_number(s.standard_errors[k], 3), 12) << "[" << report_number(s.lower95[k], 7) << ", " << report_number(s.upper95[k], 7) << "]"
          << (at_bound ? "  (at its bound)" : "") << "\n";
    }
    if (params.size() > 1) {
      out << "correlation:\n" << report_pad("", width);
      for (const auto& p : params) out << report_pad(p.key, 12);
      out << "\n";
      for (std::size_t i = 0; i < params.size(); ++i) {
        out << report_pad(params[i].key, width);
        for (std::size_t j = 0; j < params.size(); ++j) {
          std::ostringstream c;
          c << std::fixed << std::setprecision(3) << s.correlation(static_cast<int>(i), static_cast<int>(j));
          out << report_pad(c.str(), 12);
        }
        out << "\n";
      }
    }
    for (std::size_t i = 0; i < params.size(); ++i)
      for (std::size_t j = i + 1; j < params.size(); ++j) {
        const double c = s.correlation(static_cast<int>(i), static_cast<int>(j));
        if (std::abs(c) >= kStrongCorrelation && s.indistinct.empty())
          out << "note: " << params[i].key << " and " << params[j].key << " are strongly correlated (" << report_number(c, 4)
              << "): this data tells them apart poorly\n";
      }
    out << "residual standard deviation (weighted): " << report_number(std::sqrt(s.sigma2), 4) << " on " << s.degrees_of_freedom
        << " degrees of freedom; information condition number " << report_number(s.condition, 3) << "\n";
  }
  out << "residual RMS per signal, before -> after:\n";
  for (std::size_t e = 0; e < problem.experiments().size(); ++e) {
    const Experiment& x = problem.experiments()[e];
    for (std::size_t o = 0; o < x.outputs.size(); ++o) {
      const std::string name = x.data->names[x.outputs[o].column];
      out << "  " << x.data->path << ": " << report_pad(name + (name == x.outputs[o].source.label ? "" : " (" + x.outputs[o].source.label + ")"), 32)
          << report_pad(report_number(outcome.rms_before[e][o], 4), 12) << "-> " << report_number(outcome.rms_after[e][o], 4) << "\n";
    }
  }
}

std::string indistinct_message(const FitProblem& problem, const FitStatistics& statistics) {
  std::string message;
  for (const auto& group : statistics.indistinct) {
    if (!message.empty()) message += "; ";
    std::string names;
    for (std::size_t i = 0; i < group.parameters.size(); ++i)
      names += (i == 0 ? "" : i + 1 == group.parameters.size() ? " and " : ", ") + problem.parameters()[group.parameters[i]].key;
    if (group.parameters.size() < 2) {
      message += "the data does not depend on " + names;
      continue;
    }
    std::ostringstream c;
    c << std::fixed << std::setprecision(4) << group.correlation;
    message += names + " cannot be told apart from this data (correlation " + c.str() +
               "; the sensitivity matrix is near-singular, condition number " + report_number(statistics.condition, 3) +
               "): fix one of them, or fit on data that moves them differently";
  }
  return message;
}

void write_overlay(const std::string& path, const FitProblem& problem, const FitOutcome& outcome,
                   const std::vector<std::string>& comment) {
  std::ofstream out(path);
  if (!out) throw UserError(SourceLocation{path, 0, 0}, "cannot write the overlay");
  for (const auto& line : comment) out << "# " << line << "\n";
  const Eigen::VectorXd values = problem.values(outcome.solve.z);
  for (std::size_t i = 0; i < problem.parameters().size(); ++i) {
    char text[40];
    std::snprintf(text, sizeof(text), "%.17g", values[static_cast<int>(i)]);
    out << problem.parameters()[i].key << ": " << text;
    if (outcome.solve.converged)
      out << "  # +- " << report_number(outcome.statistics.standard_errors[static_cast<int>(i)], 3) << " (1 standard error)";
    out << "\n";
  }
  if (!out) throw UserError(SourceLocation{path, 0, 0}, "cannot write the overlay");
}

}  // namespace rigflow::fit

namespace rigflow::fit {

void write_comparison(const std::string& path, const FitProblem& problem, const Eigen::VectorXd& start,
                      const Eigen::VectorXd& estimate) {
  std::ofstream out(path);
  if (!out) throw UserError(SourceLocation{path, 0, 0}, "cannot write the comparison");
  const std::vector<Eigen::MatrixXd> before = problem.modelled(start), after = problem.modelled(estimate);
  const auto& experiments = problem.experiments();
  // The columns: the outputs of the first experiment (every experiment of a fit compares the
  // same model outputs; one that lacks one leaves it empty).
  std::vector<std::string> labels;
  for (const auto& o : experiments.front().outputs) labels.push_back(o.source.label);
  out << "experiment,t";
  for (const auto& label : labels) out << "," << label << ".measured," << label << ".before," << label << ".after";
  out << "\n" << std::setprecision(10);
  for (std::size_t e = 0; e < experiments.size(); ++e) {
    const Experiment& x = experiments[e];
    for (int row = 0; row < x.data->rows(); ++row) {
      out << e << "," << x.data->time[row];
      for (const auto& label : labels) {
        int o = 0;
        while (o < static_cast<int>(x.outputs.size()) && x.outputs[o].source.label != label) ++o;
        const bool present = o < static_cast<int>(x.outputs.size()) && !std::isnan(after[e](row, o));
        if (!present) {
          out << ",,,";
          continue;
        }
        out << "," << x.data->columns[x.outputs[o].column][row] << "," << before[e](row, o) << "," << after[e](row, o);
      }
      out << "\n";
    }
  }
  if (!out) throw UserError(SourceLocation{path, 0, 0}, "cannot write the comparison");
}

}  // namespace rigflow::fit
