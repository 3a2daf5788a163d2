#include "framework/sweep/sweep_runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "framework/compiled_diagram.h"
#include "framework/loader.h"
#include "framework/simulator.h"
#include "framework/values.h"

namespace rigflow::sweep {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Reduces logged signal `index` (columns [first, first + width)) to a metric.
double evaluate_metric(const Metric& m, const ResultTable& table, int first, int width, long events,
                       const std::vector<double>& target) {
  const int rows = table.rows();
  switch (m.kind) {
    case Metric::Kind::kEvents:
      return static_cast<double>(events);
    case Metric::Kind::kValue:
      return kNaN;  // evaluated from the variables, not the signals
    case Metric::Kind::kFinal:
      return table.value(rows - 1, first);
    case Metric::Kind::kMaxAbs: {
      double peak = 0;
      for (int r = 0; r < rows; ++r)
        for (int c = first; c < first + width; ++c) peak = std::max(peak, std::abs(table.value(r, c)));
      return peak;
    }
    case Metric::Kind::kChanges: {
      double changes = 0;
      for (int r = 1; r < rows; ++r) changes += table.value(r, first) != table.value(r - 1, first);
      return changes;
    }
    case Metric::Kind::kSettled: {
      for (int r = 0; r < rows; ++r) {
        if (table.times()[r] < m.by) continue;
        for (int c = 0; c < width; ++c) {
          const double goal = target.size() == 1 ? target[0] : target[c];
          if (!(std::abs(table.value(r, first + c) - goal) <= m.band)) return 0.0;
        }
      }
      return 1.0;
    }
  }
  return kNaN;
}

std::string csv_text(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

std::string number_text(double v) {
  if (std::isnan(v)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// The shortest text that reads back as the same double (1e-07 rather than 9.9999999999999995e-08).
std::string exact_text(double v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

}  // namespace

namespace {

bool is_initial_state(const std::string& target) {
  const std::string suffix = ".initial";
  return target.size() > suffix.size() && target.compare(target.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

SweepWorker::SweepWorker(const SweepSpec& spec, const BlockRegistry& registry) : spec_(spec), registry_(registry) {}

SweepWorker::~SweepWorker() = default;

void SweepWorker::build(const std::map<std::string, std::string>& overrides) {
  LoadOptions options;
  options.overrides = overrides;
  DiagramSpec diagram_spec = load_diagram_text(spec_.diagram_text, spec_.diagram_path, options);
  // Log exactly what the metrics read, nothing else.
  diagram_spec.log.clear();
  for (const auto& m : spec_.metrics)
    if (m.kind != Metric::Kind::kEvents && m.kind != Metric::Kind::kValue) diagram_spec.log.push_back(m.signal);
  // Designs are reused when nothing they read changed: fingerprint each block by the values
  // set in it (and every block by the diagram parameters set), initial states left out: no
  // design reads them.
  reuse_.fingerprints.clear();
  for (const auto& [target, value] : overrides) {
    if (is_initial_state(target)) continue;
    const size_t dot = target.rfind('.');
    reuse_.fingerprints[dot == std::string::npos ? std::string() : target.substr(0, dot)] += target + "=" + value + ";";
  }
  Diagram diagram = build_diagram(diagram_spec, registry_, {}, &reuse_);
  if (spec_.t_end > 0) diagram.simulation.t_end = spec_.t_end;
  const SimulationSpec settings = diagram.simulation;
  simulator_.reset();
  compiled_ = std::make_unique<CompiledDiagram>(std::move(diagram));
  simulator_ = std::make_unique<Simulator>(*compiled_, settings);
  ++builds_;
  // Where each initial-state setting goes, for the runs that change only those.
  initial_blocks_.assign(spec_.settings.size(), -1);
  reusable_ = true;
  for (size_t k = 0; k < spec_.settings.size(); ++k) {
    const std::string& target = spec_.settings[k].target;
    if (!is_initial_state(target)) continue;
    initial_blocks_[k] = compiled_->diagram().block_index(target.substr(0, target.size() - 8));
    reusable_ = reusable_ && initial_blocks_[k] >= 0;  // an instance's port, say: rebuild every run
  }
}

RunResult SweepWorker::run(const RunPoint& point) {
  RunResult result;
  result.index = point.index;
  result.metrics.assign(spec_.metrics.size(), kNaN);
  const std::vector<std::vector<double>> values = setting_values(spec_, point);  // evaluated once
  const std::map<std::string, std::string> overrides = overrides_from(spec_, values);
  std::map<std::string, std::string> structural;
  for (const auto& [target, value] : overrides)
    if (!is_initial_state(target)) structural.emplace(target, value);
  if (!compiled_ || !reusable_ || structural != built_structure_) {
    build(overrides);
    built_structure_ = structural;
  } else {
    // Only initial states differ from the build: the compiled diagram serves this run as it is.
    for (size_t k = 0; k < values.size(); ++k)
      if (initial_blocks_[k] >= 0)
        simulator_->set_initial_state(initial_blocks_[k],
                                      Eigen::Map<const Eigen::VectorXd>(values[k].data(), values[k].size()));
  }
  const CompiledDiagram& compiled = *compiled_;
  const SweepSpec& spec = spec_;
  Simulator& simulator = *simulator_;
  ResultTable table;
  try {
    simulator.run(table);
    result.ok = true;
  } catch (const SimulationError& e) {
    result.reason = e.what();
  }
  if (table.rows() == 0) return result;
  const Scope scope = variable_scope(spec, point);
  int column = 0;
  size_t logged = 0;
  for (size_t i = 0; i < spec.metrics.size(); ++i) {
    const Metric& m = spec.metrics[i];
    if (m.kind == Metric::Kind::kValue) {
      result.metrics[i] = evaluate_scalar(m.expression, scope, m.target_where);
      continue;
    }
    int width = 0;
    if (m.kind != Metric::Kind::kEvents) width = compiled.diagram().logged()[logged++].source.width;
    if ((m.kind == Metric::Kind::kFinal || m.kind == Metric::Kind::kChanges) && width != 1)
      throw UserError(m.signal.where, "metric '" + m.name + "' needs one element; select it, e.g. " + m.signal.text + "[0]");
    std::vector<double> target;
    for (const auto& expression : m.target) target.push_back(evaluate_scalar(expression, scope, m.target_where));
    if (m.kind == Metric::Kind::kSettled && target.size() != 1 && static_cast<int>(target.size()) != width)
      throw UserError(m.target_where, "metric '" + m.name + "': " + std::to_string(target.size()) +
                                          " targets for a signal of width " + std::to_string(width));
    if (result.ok || m.kind == Metric::Kind::kMaxAbs)
      result.metrics[i] = evaluate_metric(m, table, column, width, simulator.statistics().events, target);
    column += width;
  }
  return result;
}

long SweepWorker::designs_reused() const { return reuse_.cache.reused; }

RunResult run_one(const SweepSpec& spec, const RunPoint& point, const BlockRegistry& registry) {
  return SweepWorker(spec, registry).run(point);
}

std::string results_preamble(const SweepSpec& spec) {
  std::ostringstream out;
  out << "# rigflow sweep results\n"
      << "# version: 0.1.0\n"
      << "# sweep_file: " << spec.file << "\n"
      << "# sweep_hash: fnv1a64:" << content_hash(spec.sweep_text) << "\n"
      << "# diagram: " << spec.diagram_path << "\n"
      << "# diagram_hash: fnv1a64:" << content_hash(spec.diagram_text) << "\n"
      << "# seed: " << spec.seed << "\n";
  const SimulationSpec& sim = spec.simulation;
  const SolverSpec& solver = sim.solver;
  // The settings every run simulates with; numbers read back exactly, 0 means the default.
  out << "# simulation: t_start=" << exact_text(sim.t_start) << " t_end=" << exact_text(sim.t_end)
      << " dt_out=" << exact_text(sim.dt_out) << "\n"
      << "# solver: method=" << solver_method_name(solver.method) << " rtol=" << exact_text(solver.rtol)
      << " atol=" << exact_text(solver.atol) << " max_step=" << exact_text(solver.max_step)
      << " initial_step=" << exact_text(solver.initial_step) << " step=" << exact_text(solver.step)
      << " max_steps=" << solver.max_steps << "\n";
  out << "run";
  for (const auto& v : spec.variables) out << "," << v.name;
  out << ",status";
  for (const auto& m : spec.metrics) out << "," << m.name;
  out << ",reason\n";
  return out.str();
}

std::string format_row(const RunPoint& point, const RunResult& result) {
  std::string row = std::to_string(point.index);
  for (double v : point.values) row += "," + number_text(v);
  row += result.ok ? ",ok" : ",failed";
  for (double m : result.metrics) row += "," + number_text(m);
  row += "," + (result.reason.empty() ? std::string() : csv_text(result.reason));
  return row;
}

std::vector<std::pair<long, std::string>> read_journal(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  std::vector<std::pair<long, std::string>> rows;
  // Rows are written whole with their newline; text after the last newline is a row cut short
  // by an interruption, and that run is simply done again.
  size_t start = 0;
  for (size_t end = all.find('\n'); end != std::string::npos; start = end + 1, end = all.find('\n', start)) {
    const std::string line = all.substr(start, end - start);
    if (line.empty()) continue;
    try {
      rows.emplace_back(std::stol(line.substr(0, line.find(','))), line);
    } catch (const std::exception&) {
      // not a row of ours: ignored, the run is done again
    }
  }
  return rows;
}

void write_results(const std::string& path, const SweepSpec& spec, std::vector<std::pair<long, std::string>> rows) {
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end(), [](auto& a, auto& b) { return a.first == b.first; }), rows.end());
  std::ofstream out(path);
  if (!out) throw UserError("cannot write '" + path + "'");
  out << results_preamble(spec);
  for (const auto& [index, text] : rows) out << text << "\n";
}

SweepSummary run_sweep(const SweepSpec& spec, const BlockRegistry& registry, const SweepOptions& options) {
  const std::vector<RunPoint> runs = expand_runs(spec);
  const std::string journal_path = options.out + ".partial";
  std::vector<std::pair<long, std::string>> rows;
  std::vector<char> done(runs.size(), 0);
  if (options.resume) {
    rows = read_journal(journal_path);
    for (const auto& [index, text] : rows)
      if (index >= 0 && index < static_cast<long>(runs.size())) done[index] = 1;
  } else {
    std::filesystem::remove(journal_path);
  }
  SweepSummary summary;
  summary.total = static_cast<long>(runs.size());
  for (char d : done) summary.skipped += d;

  std::ofstream journal(journal_path, std::ios::app);
  if (!journal) throw UserError("cannot write '" + journal_path + "'");
  std::mutex lock;  // guards journal, rows and summary (never held while simulating)
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  auto worker = [&]() {
    SweepWorker runner(spec, registry);  // one per thread: its compiled diagram serves many runs
    for (;;) {
      if (options.stop && options.stop->load()) return;
      const size_t i = next++;
      if (i >= runs.size()) return;
      if (done[i]) continue;
      RunResult result;
      try {
        result = runner.run(runs[i]);
      } catch (...) {
        std::lock_guard<std::mutex> guard(lock);
        if (!error) error = std::current_exception();
        return;
      }
      const std::string row = format_row(runs[i], result);
      std::lock_guard<std::mutex> guard(lock);
      journal << row << "\n" << std::flush;
      rows.emplace_back(runs[i].index, row);
      ++summary.finished;
      summary.failed += result.ok ? 0 : 1;
      if (options.progress) options.progress(summary.finished + summary.skipped, summary.total);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, options.threads); ++t) pool.emplace_back(worker);
  for (auto& thread : pool) thread.join();
  journal.close();
  if (error) std::rethrow_exception(error);
  if (summary.finished + summary.skipped < summary.total) {
    summary.interrupted = true;
    return summary;
  }
  write_results(options.out, spec, rows);
  std::filesystem::remove(journal_path);
  return summary;
}

std::string timing_line(long runs, double seconds) {
  std::ostringstream line;
  line << std::fixed << std::setprecision(3) << "sweep: " << runs << " runs in " << seconds << " s ("
       << std::setprecision(1) << (seconds > 0 ? static_cast<double>(runs) / seconds : 0.0)
       << " runs/s), not counting start-up\n";
  return line.str();
}

}  // namespace rigflow::sweep
