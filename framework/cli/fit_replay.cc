#include "framework/cli/fit_replay.h"

#include <cstdlib>

#include "framework/cli/replay_io.h"
#include "framework/cli/rig_common.h"

namespace rigflow::cli {

void replay_commands(const std::string& diagram, RtLogRigs& rigs, fit::FitData& data) {
  if (!data.is_rt_log())
    throw UserError(SourceLocation{data.path, 1, 1}, "--inputs replay needs an rt log (rigflow rt --log), not a results file");
  RtLog log;
  log.path = data.path;
  log.meta = data.meta;
  log.header = data.names;
  log.first_row_line = data.lines.front();
  for (int r = 0; r < data.rows(); ++r) {
    std::vector<double> row;
    for (const auto& column : data.columns) row.push_back(column[r]);
    log.rows.push_back(std::move(row));
  }
  const auto period_line = data.meta.find("period");
  const double period = period_line == data.meta.end() ? 0 : std::strtod(period_line->second.c_str(), nullptr);
  if (!(period > 0)) throw UserError(SourceLocation{data.path, 1, 1}, "the rt log has no positive '# period:' line");
  const hwio::RigSpec& rig = rigs.of(data);
  auto compiled = compile_for_rig(diagram, rig);
  realtime::RealtimeOptions options = realtime_options(rig, period, 0, -1, /*no_realtime=*/true);
  options.time_blocks = false;
  ReplayIo io(rig, *compiled, period, log);
  realtime::RealtimeExecutor executor(*compiled, options, &io, nullptr);
  std::vector<int> command_columns;
  for (const auto& a : rig.actuators)
    command_columns.push_back(ReplayIo::required_column(log, "rig.command." + hwio::channel_name(a)));
  const int tick_column = ReplayIo::required_column(log, "tick");
  executor.begin_offline();
  int kept = data.rows();
  for (int r = 0; r < data.rows(); ++r) {
    io.set_row(log.rows[r]);
    if (!executor.offline_tick(static_cast<std::int64_t>(log.rows[r][tick_column]))) {
      kept = r;
      break;
    }
    for (std::size_t a = 0; a < command_columns.size(); ++a) data.columns[command_columns[a]][r] = io.commands()[a];
  }
  if (kept < data.rows()) {
    for (auto& column : data.columns) column.resize(kept);
    data.time.resize(kept);
    data.lines.resize(kept);
  }
}

}  // namespace rigflow::cli
