// The host link of `rigflow rt`, offline: what `rigflow replay` and `rigflow fit --inputs
// replay` run the controller with, tick by tick, from a log's rows.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "framework/cli/rt_log.h"
#include "framework/compiled_diagram.h"
#include "framework/error.h"
#include "framework/realtime/realtime_executor.h"
#include "hwio/rig_file.h"
#include "hwio/rig_link.h"

namespace rigflow::cli {

// What the host link does offline: the logged sensor values go where the link put the
// received ones; the commands pass the same safety envelope, and on the ticks the run was not
// armed (its `rig.armed` column 0; logs without the column were armed throughout) they are safe.
class ReplayIo : public realtime::RealtimeIo {
 public:
  ReplayIo(const hwio::RigSpec& rig, const CompiledDiagram& compiled, double period, const RtLog& log)
      : rig_(rig), period_(period), inputs_ok_column_(log.column("rig.inputs_ok")),
        armed_column_(log.column("rig.armed")) {
    for (const auto& channel : rig.sensors) {
      sensor_offsets_.push_back(hwio::output_signal_offset(compiled, channel));
      sensor_columns_.push_back(required_column(log, "rig.sensor." + hwio::channel_name(channel)));
    }
    for (const auto& channel : rig.actuators) {
      actuator_offsets_.push_back(hwio::input_source_offset(compiled, channel));
      last_.push_back(channel.safe);  // the host arms from safe commands
    }
    commands_.assign(rig.actuators.size(), 0.0);
  }
  static int required_column(const RtLog& log, const std::string& name) {
    const int column = log.column(name);
    if (column < 0)
      throw UserError(SourceLocation{log.path, 1, 1}, "the log has no column '" + name +
                                                          "': was the run made with this rig file?");
    return column;
  }
  void bind(Workspace& workspace) override { signals_ = workspace.signals.data(); }
  void set_row(const std::vector<double>& row) { row_ = &row; }
  bool inputs_ok() const { return inputs_ok_column_ < 0 || (*row_)[inputs_ok_column_] != 0; }
  bool read_inputs(std::int64_t, double) override {
    if (!inputs_ok()) return false;  // the rig run lost its inputs on this tick and stopped
    for (std::size_t s = 0; s < sensor_offsets_.size(); ++s) signals_[sensor_offsets_[s]] = (*row_)[sensor_columns_[s]];
    return true;
  }
  bool write_outputs(std::int64_t, double) override {
    const bool armed = armed_column_ < 0 || (*row_)[armed_column_] != 0;
    for (std::size_t a = 0; a < actuator_offsets_.size(); ++a)
      commands_[a] = last_[a] = armed ? hwio::apply_envelope(rig_.actuators[a], signals_[actuator_offsets_[a]],
                                                             last_[a], period_)
                                      : rig_.actuators[a].safe;
    return true;
  }
  void write_safe_outputs() override {}
  const std::vector<double>& commands() const { return commands_; }

 private:
  const hwio::RigSpec& rig_;
  double period_;
  int inputs_ok_column_, armed_column_;
  std::vector<int> sensor_offsets_, sensor_columns_, actuator_offsets_;
  std::vector<double> last_, commands_;
  double* signals_ = nullptr;
  const std::vector<double>* row_ = nullptr;
};

}  // namespace rigflow::cli
