// `rigflow rt --monitor [ADDR:]PORT`: the options and the life cycle of the live monitor
// (framework/monitor/, docs/monitor.md), kept apart from rt_command.cc.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "framework/compiled_diagram.h"
#include "framework/monitor/monitor_server.h"
#include "framework/realtime/realtime_executor.h"
#include "hwio/rig_twin.h"

namespace rigflow::cli {

struct MonitorCliOptions {
  std::string address;  // empty: no monitor
  std::string signals;  // comma-separated; empty: the diagram's logged signals
  double rate = 100;    // samples per second streamed
};

void add_monitor_options(CLI::App* command, MonitorCliOptions& options);

class RtMonitor {
 public:
  // Null without --monitor. Sets options.observer; `compiled` must outlive the monitor.
  static std::unique_ptr<RtMonitor> create(const MonitorCliOptions& cli, CompiledDiagram& compiled,
                                           realtime::RealtimeOptions& options);
  // rt --twin: plots each sensor's residual (twin.residual.CHANNEL) beside the signals.
  void add_twin_residuals(const hwio::RigTwin& twin, const hwio::RigSpec& rig);
  // Binds to the executor's signals, starts the server and prints the page's address.
  void start(realtime::RealtimeExecutor& executor);

 private:
  RtMonitor(const MonitorCliOptions& cli, CompiledDiagram& compiled, double period);
  monitor::MonitorChannel channel_;
  monitor::MonitorServer server_;
};

}  // namespace rigflow::cli
