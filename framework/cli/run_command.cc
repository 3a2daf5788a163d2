// rigflow run FILE [...]: simulates a diagram and writes its logged signals.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "blocks/standard_blocks.h"
#include "framework/cli/command_registry.h"
#include "framework/cli/commands.h"
#include "framework/cli/scope_pictures.h"
#include "framework/cli/step_metrics_report.h"
#include "framework/compiled_diagram.h"
#include "framework/csv_writer.h"
#include "framework/loader.h"
#include "framework/overlay.h"
#include "framework/mat_writer.h"
#include "framework/plot/result_file.h"
#include "framework/progress.h"
#include "framework/simulator.h"

namespace rigflow::cli {

namespace {

struct RunOptions {
  std::string file;
  double t_end = 0, rtol = 0, atol = 0, step = 0, dt_out = 0;
  std::string solver;
  std::vector<std::string> sets, overlays;
  std::string out = "results.csv";
  std::string plot;
  bool stats = false, json = false;
  MetricsRequest metrics;
};


class NullSink : public ResultSink {
 public:
  void begin(const std::vector<std::string>&) override {}
  void write(double, const double*) override {}
};

// Passes rows on to the results file, keeps them for the pictures if asked, and moves the
// progress bar (shown on a terminal once the run takes longer than a second).
class RunSink : public ResultSink {
 public:
  RunSink(ResultSink& file, ResultTable* keep, ProgressBar& progress, double t0)
      : file_(file), keep_(keep), progress_(progress), t0_(t0) {}
  void begin(const std::vector<std::string>& labels) override {
    file_.begin(labels);
    if (keep_) keep_->begin(labels);
  }
  void write(double t, const double* values) override {
    file_.write(t, values);
    if (keep_) keep_->write(t, values);
    progress_.update(t - t0_);
  }
  void end() override {
    progress_.finish();
    file_.end();
  }

 private:
  ResultSink& file_;
  ResultTable* keep_;
  ProgressBar& progress_;
  double t0_;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void print_statistics(const SolverStatistics& s, bool json, double wall_seconds) {
  if (json) {
    std::cout << "{\"steps\": " << s.steps << ", \"rhs_evaluations\": " << s.rhs_evaluations
              << ", \"jacobian_evaluations\": " << s.jacobian_evaluations
              << ", \"root_evaluations\": " << s.root_evaluations << ", \"events\": " << s.events
              << ", \"sample_hits\": " << s.sample_hits << ", \"reinitialisations\": " << s.reinitialisations
              << ", \"error_test_failures\": " << s.error_test_failures
              << ", \"jacobian_rhs_evaluations\": " << s.jacobian_rhs_evaluations
              << ", \"jacobian_nonzeros\": " << s.jacobian_nonzeros
              << ", \"jacobian_column_groups\": " << s.jacobian_column_groups << ", \"linear_solver\": "
              << json_string(s.linear_solver)
              << ", \"wall_seconds\": " << json_number(wall_seconds) << "}\n";
    return;
  }
  std::cout << "solver statistics:\n"
            << "  steps:                " << s.steps << "\n"
            << "  rhs evaluations:      " << s.rhs_evaluations << "\n"
            << "  jacobian evaluations: " << s.jacobian_evaluations << "\n"
            << "  root evaluations:     " << s.root_evaluations << "\n"
            << "  events:               " << s.events << "\n"
            << "  sample hits:          " << s.sample_hits << "\n"
            << "  error-test failures:  " << s.error_test_failures << "\n";
  if (!s.linear_solver.empty()) {
    std::cout << "  linear solver:        " << s.linear_solver << "\n"
              << "  jacobian rhs evals:   " << s.jacobian_rhs_evaluations << "\n";
    if (s.jacobian_nonzeros > 0)
      std::cout << "  jacobian pattern:     " << s.jacobian_nonzeros << " nonzeros, " << s.jacobian_column_groups
                << " column groups (0: analytic)\n";
  }
  std::cout << "  wall time:            " << wall_seconds << " s\n";
}

}  // namespace

std::map<std::string, std::string> parse_sets(const std::vector<std::string>& sets) {
  std::map<std::string, std::string> overrides;
  for (const auto& s : sets) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UserError("--set " + s + ": expected BLOCK.PARAM=VALUE or PARAMETER=VALUE");
    overrides[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return overrides;
}

void add_overlay_option(CLI::App* command, std::vector<std::string>& overlays) {
  command->add_option("--overlay", overlays,
                      "a YAML file of BLOCK.PARAM: VALUE entries applied like --set, e.g. rigflow fit --out (repeatable)");
}

Action add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "Simulate a diagram offline and write its logged signals");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("FILE", o->file, "diagram file")->required();
  cmd->add_option("--t-end", o->t_end, "end time in seconds (overrides simulation.t_end)");
  cmd->add_option("--solver", o->solver, "bdf, adams, rk4 or euler")
      ->check(CLI::IsMember(solver_method_names()));
  cmd->add_option("--rtol", o->rtol, "relative tolerance")->check(CLI::PositiveNumber);
  cmd->add_option("--atol", o->atol, "absolute tolerance")->check(CLI::PositiveNumber);
  cmd->add_option("--step", o->step, "fixed step for rk4/euler, in seconds")->check(CLI::PositiveNumber);
  cmd->add_option("--dt-out", o->dt_out, "output interval in seconds")->check(CLI::PositiveNumber);
  cmd->add_option("--set", o->sets, "BLOCK.PARAM=VALUE or PARAMETER=VALUE (repeatable)");
  add_overlay_option(cmd, o->overlays);
  cmd->add_option("--out", o->out, "results file: .csv or .mat (default results.csv)");
  cmd->add_option("--plot", o->plot, "also draw every logged port into this .png or .svg (one subplot each)");
  cmd->add_flag("--stats", o->stats, "print solver statistics");
  cmd->add_flag("--json", o->json, "print statistics and the result path as JSON");
  auto* metrics = cmd->add_option("--metrics", o->metrics.signal,
                                  "step metrics of SIGNAL (block.port[i], one element): rise time, settling time, "
                                  "overshoot, undershoot, peak (MATLAB stepinfo's definitions, docs/control.md)");
  cmd->add_option("--metrics-reference", o->metrics.reference,
                  "the reference SIGNAL: the step is where it first changes; the steady-state error is its last "
                  "value less the signal's")
      ->needs(metrics);
  cmd->add_option("--settling-band", o->metrics.settling_band, "settling band as a fraction of the step (default 0.02)")
      ->check(CLI::Range(1e-9, 1.0))
      ->needs(metrics);
  cmd->add_option_function<double>(
         "--step-time", [o](double t) { o->metrics.step_time = t; },
         "time of the step (s; default: where the reference changes, or the start)")
      ->needs(metrics);
  return [o]() {
    Diagram diagram = build_diagram(load_diagram_with_overlays(o->file, o->overlays, parse_sets(o->sets),
                                                               command_registry()),
                                    command_registry());
    SimulationSpec& sim = diagram.simulation;
    if (o->t_end > 0) sim.t_end = o->t_end;
    if (!(sim.t_end > sim.t_start)) throw UserError("--t-end must be later than t_start");
    if (!o->solver.empty()) sim.solver.method = *solver_method_from_name(o->solver);  // checked by IsMember
    if (o->rtol > 0) sim.solver.rtol = o->rtol;
    if (o->atol > 0) sim.solver.atol = o->atol;
    if (o->step > 0) sim.solver.step = o->step;
    if (o->dt_out > 0) sim.dt_out = o->dt_out;
    const SimulationSpec settings = sim;
    if (!o->plot.empty() && !ends_with(o->plot, ".png") && !ends_with(o->plot, ".svg"))
      throw UserError("--plot " + o->plot + ": the picture's name must end in .png or .svg");
    const bool want_metrics = !o->metrics.signal.empty();
    const MetricsColumns metric_columns = want_metrics ? log_metrics_signals(diagram, o->metrics) : MetricsColumns{};
    const bool scopes = log_scope_inputs(diagram);
    CompiledDiagram compiled(std::move(diagram));
    Simulator simulator(compiled, settings);
    ProgressBar progress("run", settings.t_end - settings.t_start, "s");
    const auto start = std::chrono::steady_clock::now();
    ResultTable table;  // every row, for a .mat file or the pictures
    const bool pictures = scopes || !o->plot.empty();
    if (ends_with(o->out, ".mat")) {
      NullSink none;
      RunSink sink(none, &table, progress, settings.t_start);
      try {
        simulator.run(sink);
      } catch (const SimulationError&) {
        write_mat_file(o->out, table);  // keep what was computed
        throw;
      }
      write_mat_file(o->out, table);
    } else {
      CsvWriter writer(o->out);
      RunSink sink(writer, pictures || want_metrics ? &table : nullptr, progress, settings.t_start);
      simulator.run(sink);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // the sidecar that event markers come from; a stale one of an earlier run must not stay
    const std::string events_path = plot::events_sidecar_path(o->out);
    if (compiled.num_zero_crossings() > 0)
      plot::write_events(events_path, plot::fired_events(simulator, compiled));
    else
      std::filesystem::remove(events_path);
    const auto units = plot::column_units(compiled);
    const std::string units_path = plot::units_sidecar_path(o->out);
    if (std::any_of(units.begin(), units.end(), [](const std::string& u) { return !u.empty(); }))
      plot::write_units(units_path, column_labels(compiled), units);
    else
      std::filesystem::remove(units_path);
    std::vector<std::string> drawn;
    if (pictures) drawn = draw_run_pictures(compiled, simulator, table, o->out, o->plot);
    std::ostringstream metrics_text;
    std::string metrics_json;
    if (want_metrics) report_step_metrics(table, metric_columns, o->metrics, metrics_text, metrics_json);
    if (o->json) {
      std::cout << "{\"results\": " << json_string(o->out) << ", \"statistics\": ";
      print_statistics(simulator.statistics(), true, wall);
      if (!drawn.empty()) {  // after the statistics: readers of the older output keep working
        std::cout << ", \"pictures\": [";
        for (size_t i = 0; i < drawn.size(); ++i) std::cout << (i ? ", " : "") << json_string(drawn[i]);
        std::cout << "]";
      }
      if (want_metrics) std::cout << ", \"metrics\": " << metrics_json;
      std::cout << "}\n";
    } else {
      std::cout << "wrote " << o->out << "\n";
      for (const auto& picture : drawn) std::cout << "wrote " << picture << "\n";
      if (o->stats) print_statistics(simulator.statistics(), false, wall);
      std::cout << metrics_text.str();
    }
    return 0;
  };
}

}  // namespace rigflow::cli
