// rigflow fit DIAGRAM --data LOG.csv [--data ...] --param BLOCK.PARAM ...: estimates a block's
// numeric parameters so that, driven by the logged inputs, it reproduces the logged signals
// (framework/fit/, docs/fit.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <limits>
#include <memory>

#include "framework/cli/command_registry.h"
#include "framework/cli/commands.h"
#include "framework/cli/fit_experiments.h"
#include "framework/cli/fit_replay.h"
#include "framework/error.h"
#include "framework/fit/fit.h"
#include "framework/fit/fit_report.h"
#include "framework/fit/rig_clock.h"
#include "framework/overlay.h"
#include "hwio/register.h"
#include "hwio/rig_file.h"

namespace rigflow::cli {

namespace {

struct FitOptions {
  std::string diagram, out, compare, inputs = "log";
  std::string clock;  // "rig", "host", or "": rig where an rt log has rig.sequence
  std::vector<std::string> data, params, bounds, sets, overlays;
  ExperimentOptions experiments;
  fit::FitSettings settings;
  fit::SolveSettings solve;
};

double bound_number(const std::string& text, const std::string& option) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || std::isnan(value))
    throw UserError("--bounds " + option + ": '" + text + "' is not a number");
  return value;
}

void apply_bounds(const std::vector<std::string>& bounds, std::vector<fit::FitParameter>& params) {
  for (const auto& text : bounds) {
    const auto eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos)
      throw UserError("--bounds " + text + ": expected BLOCK.PARAM=LOWER:UPPER");
    const std::string key = text.substr(0, eq);
    fit::FitParameter* p = nullptr;
    for (auto& q : params)
      if (q.key == key) p = &q;
    if (!p) throw UserError("--bounds " + text + ": '" + key + "' is not one of the --param parameters");
    const double lower = bound_number(text.substr(eq + 1, colon - eq - 1), text),
                 upper = bound_number(text.substr(colon + 1), text);
    if (!(lower < upper))
      throw UserError("--bounds " + text + ": the bounds are reversed (the lower " + text.substr(eq + 1, colon - eq - 1) +
                      " is not below the upper " + text.substr(colon + 1) + ")");
    p->lower = lower;
    p->upper = upper;
    if (p->start < lower || p->start > upper) p->start = std::clamp(p->start, lower, upper);
  }
}

// Each rt log re-timed on the rig's ticks (fit/rig_clock.h), unless --clock host; by default
// only a log with the column rig.sequence. The experiments then point into `retimed`.
void use_rig_clock(const std::string& clock, RtLogRigs& rigs, const std::vector<fit::FitData>& data,
                   std::vector<fit::Experiment>& experiments, std::deque<fit::RigClockLog>& retimed) {
  for (std::size_t e = 0; e < data.size(); ++e) {
    if (!data[e].is_rt_log() || clock == "host") continue;
    if (clock.empty() && data[e].column("rig.sequence") < 0) continue;
    std::vector<int> sensor_columns;
    for (const auto& out : experiments[e].outputs) sensor_columns.push_back(out.column);
    // The rig's own tick: the host's rows are fewer where it skipped periods.
    const double period = rigs.of(data[e]).period;
    retimed.push_back(fit::on_rig_clock(data[e], sensor_columns, period));
    experiments[e].data = &retimed.back().data;
    experiments[e].compared = retimed.back().received;
    experiments[e].breaks = retimed.back().breaks;
    experiments[e].assumed_inputs = retimed.back().assumed;
    const fit::RigClockLog& on_rig = retimed.back();
    if (on_rig.on_ticks)
      std::cout << "fit: " << data[e].path << " on the rig's ticks (rig.tick): " << on_rig.repeated
                << " host ticks re-read a frame, " << on_rig.missed << " frames were never read, " << on_rig.skipped
                << " rig ticks made no frame (a late tick skipped them), " << on_rig.late_frames
                << " frames of late ticks; none of those compared\n";
    else
      std::cout << "fit: " << data[e].path << " on the rig's clock: " << on_rig.repeated << " host ticks re-read a frame, "
                << on_rig.missed << " frames were never read (not compared), " << on_rig.breaks.size()
                << " stall(s) of two periods or more (a segment ends at each)\n";
    const fit::RigClockLog& log = retimed.back();
    if (log.said > 0)
      std::cout << "fit: the rig named the command it applied at " << log.said << " of " << log.data.rows()
                << " ticks; at " << log.late << " of them not the one computed from the tick before; "
                << log.assumed.size() << " assumed (a segment starts where each acts)\n";
    else
      std::cout << "fit: the log does not say which command the rig applied (rig.applied): assumed the one "
                   "computed from the tick before\n";
  }
}

int run_fit_command(const FitOptions& o) {
  const BlockRegistry& registry = command_registry();
  const DiagramSpec spec = load_diagram_with_overlays(o.diagram, o.overlays, parse_sets(o.sets), registry);
  const Diagram diagram = build_diagram(spec, registry);  // first: it reports the file's mistakes
  std::string block;
  for (const auto& key : o.params) {
    const auto dot = key.rfind('.');
    if (dot == std::string::npos || dot == 0)
      throw UserError("--param " + key + ": expected BLOCK.PARAM, a numeric parameter of a block");
    if (block.empty()) block = key.substr(0, dot);
    if (key.substr(0, dot) != block)
      throw UserError("--param " + key + ": the fitted parameters must belong to one block ('" + block +
                      "' so far); rigflow fit models one block");
  }
  std::vector<fit::FitData> data;
  for (const auto& path : o.data) data.push_back(fit::read_fit_data(path));
  RtLogRigs rigs(o.experiments.rig);
  if (o.inputs == "replay")
    for (auto& d : data) replay_commands(o.diagram, rigs, d);
  const std::string replaced = rig_model_block(data, rigs);
  if (!replaced.empty() && replaced != block)
    throw UserError("--param " + o.params.front() + ": the rt logs' rig replaces '" + replaced +
                    "', the block the fit simulates; fit parameters of '" + replaced + "'");
  const fit::ModelBlock model(spec, block, registry);
  std::vector<fit::FitParameter> params;
  for (const auto& key : o.params) {
    for (const auto& p : params)
      if (p.key == key) throw UserError("--param " + key + ": named twice");
    params.push_back(model.parameter(key));
  }
  apply_bounds(o.bounds, params);
  std::vector<fit::Experiment> experiments;
  for (const auto& d : data) experiments.push_back(make_experiment(d, model, diagram, o.experiments, rigs));
  std::deque<fit::RigClockLog> on_rig_clock;  // a deque: the experiments point into it
  use_rig_clock(o.clock, rigs, data, experiments, on_rig_clock);
  fit::FitProblem problem(model, params, experiments, o.settings);
  constexpr double kMaxJacobianEntries = 4e7;  // 320 MB of doubles
  if (static_cast<double>(problem.num_residuals()) * problem.num_unknowns() > kMaxJacobianEntries)
    throw UserError("the fit has " + std::to_string(problem.num_residuals()) + " residuals and " +
                    std::to_string(problem.num_unknowns()) +
                    " unknowns, too many for its dense Jacobian: compare fewer rows (--decimate) or use longer --segment");
  const fit::FitOutcome outcome = fit::run_fit(problem, o.solve);
  fit::print_report(std::cout, problem, outcome);
  if (!outcome.solve.converged) {
    std::string last;
    const Eigen::VectorXd values = problem.values(outcome.solve.z);
    for (int i = 0; i < problem.num_parameters(); ++i)
    {
      char text[40];
      std::snprintf(text, sizeof(text), "%.10g", values[i]);
      last += (i ? ", " : "") + params[i].key + " = " + text;
    }
    throw UserError("the fit did not converge: " + outcome.solve.reason + "; its last iterate: " + last);
  }
  const std::string indistinct = fit::indistinct_message(problem, outcome.statistics);
  if (!indistinct.empty()) throw UserError(indistinct);
  if (!o.compare.empty()) {
    fit::write_comparison(o.compare, problem, problem.start(), outcome.solve.z);
    std::cout << "wrote " << o.compare << "\n";
  }
  if (!o.out.empty()) {
    std::vector<std::string> comment = {"rigflow fit of " + o.diagram + ", for --overlay"};
    for (const auto& path : o.data) comment.push_back("data: " + path);
    fit::write_overlay(o.out, problem, outcome, comment);
    std::cout << "wrote " << o.out << "\n";
  }
  return 0;
}

}  // namespace

Action add_fit_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("fit", "Estimate a block's parameters from logs: rt logs or results files (see docs/fit.md)");
  auto o = std::make_shared<FitOptions>();
  cmd->add_option("DIAGRAM", o->diagram, "diagram file")->required();
  cmd->add_option("--data", o->data, "rt log (rigflow rt --log) or results CSV (rigflow run) to fit (repeatable)")->required();
  cmd->add_option("--param", o->params, "BLOCK.PARAM to estimate, a number (repeatable)")->required();
  cmd->add_option("--bounds", o->bounds, "BLOCK.PARAM=LOWER:UPPER, SI (repeatable)");
  cmd->add_option("--inputs", o->inputs,
                  "rt logs: log (the logged applied commands, the default) or replay (the commands recomputed by "
                  "replaying DIAGRAM's controller on the logged sensors)")
      ->check(CLI::IsMember({"log", "replay"}));
  cmd->add_option("--input", o->experiments.inputs,
                  "BLOCK.PORT=COLUMN: the column that drives an input (default: the logged signal wired to it; rt "
                  "logs: the applied commands)");
  cmd->add_option("--output", o->experiments.outputs,
                  "BLOCK.PORT=COLUMN: a column the block's output must reproduce (default: its logged outputs; rt "
                  "logs: the sensors)");
  cmd->add_option("--hold", o->experiments.hold,
                  "inputs between rows: zoh (held, the default for rt logs) or linear (the default for results)")
      ->check(CLI::IsMember({"zoh", "linear"}));
  cmd->add_option("--segment", o->settings.segment,
                  "fit on segments of this many seconds, each from its own estimated initial state (needs the state "
                  "measured; for unstable plants)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--delay", o->settings.delay,
                  "seconds from a logged input to its effect on the block (a link's delay), rounded to whole rows")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--clock", o->clock,
                  "rt logs: rig (re-time the rows on the rig's ticks by the sensor frames' sequence numbers; the "
                  "default where the log has rig.sequence) or host (the host's rows as logged)")
      ->check(CLI::IsMember({"rig", "host"}));
  cmd->add_option("--max-step", o->settings.max_step, "RK4 step limit in seconds (default 0.001)")->check(CLI::PositiveNumber);
  cmd->add_option("--decimate", o->settings.decimate, "compare every N-th row (default 1)")->check(CLI::PositiveNumber);
  cmd->add_option("--max-evaluations", o->solve.max_evaluations, "Levenberg-Marquardt evaluation limit per pass (default 200)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rig", o->experiments.rig, "rig file for rt logs (default: the one each log names)");
  cmd->add_option("--set", o->sets, "BLOCK.PARAM=VALUE or PARAMETER=VALUE for the diagram (repeatable)");
  add_overlay_option(cmd, o->overlays);
  cmd->add_option("--compare", o->compare,
                  "write a CSV of each compared signal, measured and modelled before and after the fit");
  cmd->add_option("--out", o->out, "write the fitted values as an overlay (YAML) for --overlay");
  return [o]() { return run_fit_command(*o); };
}

}  // namespace rigflow::cli
