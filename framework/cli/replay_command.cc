// rigflow replay DIAGRAM --log RTLOG: re-runs a `rigflow rt` run's controller offline on the
// sensor values it logged, tick by tick with the same executor code, period and skipped
// periods, and checks that it computes the very same commands (and logged signals) bit for
// bit. A difference is reported at its first tick; --out writes the replayed run, so a rig
// run can be studied at the desk with more signals logged than the rig run had.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "framework/cli/commands.h"
#include "framework/cli/rig_common.h"
#include "framework/cli/replay_io.h"
#include "framework/cli/rt_log.h"
#include "framework/error.h"
#include "framework/realtime/csv_log.h"
#include "framework/simulator.h"
#include "hwio/rig_link.h"

namespace rigflow::cli {
namespace {

struct ReplayOptions {
  std::string diagram, log, rig, out;
};

// Bitwise equality; two NaNs count as equal (their payloads do not survive the CSV text).
bool same(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

std::string exact(double value) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

const std::string& meta(const RtLog& log, const std::string& key) {
  const auto found = log.meta.find(key);
  if (found == log.meta.end())
    throw UserError(SourceLocation{log.path, 1, 1}, "the log has no '# " + key +
                                                        ":' line; replay needs a log written by `rigflow rt --log`");
  return found->second;
}

int run_replay(const ReplayOptions& o) {
  const RtLog log = read_rt_log(o.log);
  if (meta(log, "rigflow-rt-log") != "1")
    throw UserError(SourceLocation{log.path, 1, 1}, "unknown rt log version '" + meta(log, "rigflow-rt-log") + "'");
  const double period = std::strtod(meta(log, "period").c_str(), nullptr);
  if (!(period > 0)) throw UserError(SourceLocation{log.path, 1, 1}, "the log's period is not positive");
  const hwio::RigSpec rig = hwio::load_rig_file(o.rig.empty() ? meta(log, "rig") : o.rig);
  auto compiled = compile_for_rig(o.diagram, rig);
  realtime::RealtimeOptions options = realtime_options(rig, period, 0, -1, /*no_realtime=*/true);
  options.time_blocks = false;
  ReplayIo io(rig, *compiled, period, log);
  realtime::RealtimeExecutor executor(*compiled, options, &io, nullptr);

  // What is compared each tick: every command, and every logged signal of the diagram that
  // the rig run logged too (a replayed diagram may log more or fewer).
  struct Compared {
    std::string name;
    int log_column;
    int signal;   // signal offset, or -1 for a command
    int command;  // actuator index, or -1
  };
  std::vector<Compared> compared;
  for (std::size_t a = 0; a < rig.actuators.size(); ++a) {
    const std::string name = "rig.command." + hwio::channel_name(rig.actuators[a]);
    compared.push_back({name, ReplayIo::required_column(log, name), -1, static_cast<int>(a)});
  }
  const std::vector<std::string> labels = column_labels(*compiled);
  std::vector<int> label_offsets;
  for (const auto& logged : compiled->diagram().logged())
    for (int i = 0; i < logged.source.width; ++i)
      label_offsets.push_back(compiled->output_offset(logged.source.block, logged.source.port) + logged.source.offset + i);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (const int column = log.column(labels[i]); column >= 0) compared.push_back({labels[i], column, label_offsets[i], -1});

  std::unique_ptr<realtime::CsvLog> out;
  if (!o.out.empty()) {
    out = std::make_unique<realtime::CsvLog>(o.out);
    std::vector<std::string> columns = {"tick", "t"};
    for (const auto& label : labels) columns.push_back(label);
    for (const auto& channel : rig.actuators) columns.push_back("replay.command." + hwio::channel_name(channel));
    out->begin(columns);
  }
  std::vector<double> record(2 + labels.size() + rig.actuators.size());

  const int tick_column = ReplayIo::required_column(log, "tick"), overrun_column = log.column("overrun");
  const int time_column = log.column("t");
  executor.begin_offline();
  const double* signals = executor.workspace().signals.data();
  long replayed = 0, differing_ticks = 0;
  double worst = 0;
  std::string first;
  bool stopped_on_lost_inputs = false;
  for (std::size_t r = 0; r < log.rows.size(); ++r) {
    const std::vector<double>& row = log.rows[r];
    const double tick_value = row[tick_column];
    const auto tick = static_cast<std::int64_t>(tick_value);
    const SourceLocation where{log.path, log.first_row_line + static_cast<int>(r), 1};
    if (static_cast<double>(tick) != tick_value || tick < 0) throw UserError(where, "'tick' is not a tick number");
    if (r == 0 && tick != 0) throw UserError(where, "the log does not start at tick 0");
    if (r > 0) {
      const auto previous = static_cast<std::int64_t>(log.rows[r - 1][tick_column]);
      if (tick <= previous) throw UserError(where, "ticks do not increase");
      // Ticks are skipped only after an overrun; any other gap is a record the run dropped.
      const bool overran = overrun_column >= 0 && log.rows[r - 1][overrun_column] != 0;
      if (tick != previous + 1 && !overran)
        throw UserError(where, "ticks " + std::to_string(previous + 1) + " .. " + std::to_string(tick - 1) +
                                   " are missing without an overrun (records dropped?); the replay cannot go on");
    }
    io.set_row(row);
    if (!executor.offline_tick(tick)) {
      stopped_on_lost_inputs = true;  // the rig run stopped here, its commands were never computed
      break;
    }
    ++replayed;
    bool differs = false;
    for (const Compared& c : compared) {
      const double replay_value = c.command >= 0 ? io.commands()[c.command] : signals[c.signal];
      const double logged = row[c.log_column];
      if (same(replay_value, logged)) continue;
      if (!differs && first.empty())
        first = "tick " + std::to_string(tick) + " (t = " + exact(time_column >= 0 ? row[time_column] : 0) + " s): " +
                c.name + " is " + exact(logged) + " in the log, the replay computes " + exact(replay_value);
      differs = true;
      worst = std::max(worst, std::abs(replay_value - logged));
    }
    differing_ticks += differs ? 1 : 0;
    if (out) {
      record[0] = tick_value;
      record[1] = time_column >= 0 ? row[time_column] : 0;
      for (std::size_t i = 0; i < label_offsets.size(); ++i) record[2 + i] = signals[label_offsets[i]];
      for (std::size_t a = 0; a < rig.actuators.size(); ++a) record[2 + labels.size() + a] = io.commands()[a];
      out->record(record.data());
    }
  }
  if (out) out->end();
  std::cout << "replay: " << replayed << " ticks of " << o.log << " replayed, " << compared.size()
            << " values compared per tick (" << rig.actuators.size() << " commands, "
            << compared.size() - rig.actuators.size() << " logged signals)\n";
  if (stopped_on_lost_inputs) std::cout << "replay: the rig run lost its inputs at the last logged tick and stopped there\n";
  if (differing_ticks > 0) {
    std::cerr << "error: the replay differs from the log at " << first << "; " << differing_ticks << " of "
              << replayed << " ticks differ, by up to " << worst << "\n";
    return 1;
  }
  std::cout << "replay: every command and logged signal reproduced bit for bit\n";
  return 0;
}

}  // namespace

Action add_replay_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("replay", "Re-run a real-time run's controller on its logged inputs (see docs/rig.md)");
  auto o = std::make_shared<ReplayOptions>();
  cmd->add_option("DIAGRAM", o->diagram, "diagram file")->required();
  cmd->add_option("--log", o->log, "log written by rigflow rt --log")->required();
  cmd->add_option("--rig", o->rig, "rig file (default: the one named in the log)");
  cmd->add_option("--out", o->out, "CSV of the replayed run: the diagram's logged signals and the commands");
  return [o]() { return run_replay(*o); };
}

}  // namespace rigflow::cli
