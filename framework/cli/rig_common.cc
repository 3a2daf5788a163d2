#include "framework/cli/rig_common.h"

#include "framework/cli/command_registry.h"

#include <signal.h>
#include <time.h>

#include "framework/loader.h"
#include "framework/overlay.h"
#include "hwio/rig_binding.h"
#include "hwio/register.h"

namespace rigflow::cli {

std::unique_ptr<CompiledDiagram> compile_for_rig(const std::string& path, const hwio::RigSpec& rig,
                                                 const std::vector<std::string>& overlays) {
  BuildOptions build;
  build.on_rig = true;
  Diagram diagram = build_diagram(load_diagram_with_overlays(path, overlays, {}, command_registry()),
                                  command_registry(), build);
  CompileOptions compile;
  compile.replaced_blocks = hwio::bind_rig(rig, diagram, path);
  return std::make_unique<CompiledDiagram>(std::move(diagram), compile);
}

std::unique_ptr<CompiledDiagram> compile_twin(const std::string& path, const hwio::RigSpec& rig,
                                              const std::vector<std::string>& overlays) {
  Diagram diagram = build_diagram(load_diagram_with_overlays(path, overlays, {}, command_registry()),
                                  command_registry());
  CompileOptions compile;
  compile.replaced_blocks = hwio::twin_replaced_blocks(rig, diagram, path);
  return std::make_unique<CompiledDiagram>(std::move(diagram), compile);
}

std::unique_ptr<CompiledDiagram> compile_for_emulator(const std::string& path, const hwio::RigSpec& rig) {
  LoadOptions load;
  load.errors_to_build = true;  // the file's mistakes all at once
  Diagram diagram = build_diagram(load_diagram_file(path, load), command_registry());
  CompileOptions compile;
  compile.replaced_blocks = hwio::command_source_blocks(rig, diagram);
  hwio::check_rig_units(rig, diagram);
  for (const auto& channel : rig.sensors) hwio::sensor_model_block(channel, diagram);  // refuses before the link opens
  return std::make_unique<CompiledDiagram>(std::move(diagram), compile);
}

realtime::RealtimeOptions realtime_options(const hwio::RigSpec& rig, double period, double duration, int cpu,
                                           bool no_realtime) {
  realtime::RealtimeOptions options;
  options.period = period > 0 ? period : rig.period;
  options.duration = duration;
  options.cpu = cpu;
  options.realtime_priority = !no_realtime;
  options.max_consecutive_overruns = rig.max_consecutive_overruns;
  return options;
}

void block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

bool wait_running(realtime::RealtimeExecutor& executor, const std::function<void()>& each_poll) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  const timespec poll{0, 20000000};
  while (executor.running()) {
    if (sigtimedwait(&set, nullptr, &poll) > 0) {
      executor.request_stop();
      return true;
    }
    if (each_poll) each_poll();
  }
  return false;
}

}  // namespace rigflow::cli
