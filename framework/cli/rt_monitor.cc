#include "framework/cli/rt_monitor.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "hwio/rig_link.h"

namespace rigflow::cli {
namespace {

std::vector<std::string> split_signals(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

monitor::ChannelOptions channel_options(const MonitorCliOptions& cli, double period) {
  monitor::ChannelOptions options;
  options.signals = split_signals(cli.signals);
  options.sample_every = std::max(1, static_cast<int>(std::floor(1.0 / (cli.rate * period) + 1e-9)));
  return options;
}

monitor::ServerOptions server_options(const MonitorCliOptions& cli, const CompiledDiagram& compiled, double period) {
  monitor::ServerOptions options;
  options.address = monitor::parse_monitor_address(cli.address);
  options.title = compiled.diagram().name;
  options.period = period;
  options.on_selftest = [](const std::string& report) { std::cerr << "monitor: selftest: " << report << "\n"; };
  return options;
}

}  // namespace

void add_monitor_options(CLI::App* command, MonitorCliOptions& options) {
  command->add_option("--monitor", options.address,
                      "serve the live monitor (page and WebSocket) on [ADDR:]PORT; ADDR defaults to 127.0.0.1 "
                      "(see docs/monitor.md)");
  command->add_option("--monitor-signals", options.signals,
                      "signals the monitor streams, e.g. plant.x,controller.u (default: the diagram's log)");
  command->add_option("--monitor-rate", options.rate, "samples per second the monitor streams (default 100)")
      ->check(CLI::Range(1.0, 10000.0));
}

RtMonitor::RtMonitor(const MonitorCliOptions& cli, CompiledDiagram& compiled, double period)
    : channel_(compiled, channel_options(cli, period)), server_(channel_, server_options(cli, compiled, period)) {}

std::unique_ptr<RtMonitor> RtMonitor::create(const MonitorCliOptions& cli, CompiledDiagram& compiled,
                                             realtime::RealtimeOptions& options) {
  if (cli.address.empty()) return nullptr;
  std::unique_ptr<RtMonitor> monitor(new RtMonitor(cli, compiled, options.period));
  options.observer = &monitor->channel_;
  return monitor;
}

void RtMonitor::add_twin_residuals(const hwio::RigTwin& twin, const hwio::RigSpec& rig) {
  for (std::size_t s = 0; s < rig.sensors.size(); ++s)
    channel_.add_external_column("twin.residual." + hwio::channel_name(rig.sensors[s]), &twin.residuals()[s]);
}

void RtMonitor::start(realtime::RealtimeExecutor& executor) {
  channel_.attach(executor.observed_workspace());
  server_.start();
  std::cerr << "rt: monitor on " << server_.url() << " (token " << server_.token() << ", WebSocket on port "
            << server_.socket_port() << ")\n";
}

}  // namespace rigflow::cli
