#include "framework/cli/rig_common.h"

#include <signal.h>
#include <time.h>

#include "framework/loader.h"
#include "hwio/hardware_block.h"
#include "hwio/register.h"

namespace rigflow::cli {

std::unique_ptr<CompiledDiagram> compile_for_rig(const std::string& path, bool on_rig) {
  Diagram diagram = build_diagram(load_diagram_file(path), hwio::standard_and_hwio_registry());
  for (int b = 0; b < diagram.num_blocks(); ++b)
    if (auto* hardware = dynamic_cast<hwio::HardwareBlock*>(&diagram.mutable_block(b))) hardware->set_on_rig(on_rig);
  return std::make_unique<CompiledDiagram>(std::move(diagram));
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

bool wait_running(realtime::RealtimeExecutor& executor) {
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
  }
  return false;
}

}  // namespace rigflow::cli
