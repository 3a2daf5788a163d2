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

std::vector<int> replaced_block_indices(const hwio::RigSpec& rig, const CompiledDiagram& compiled,
                                        const std::string& diagram_path) {
  std::vector<int> blocks;
  for (const std::string& name : rig.replaces) {
    const int block = compiled.diagram().block_index(name);
    if (block < 0)
      throw UserError(SourceLocation{rig.file, 0, 0},
                      "'replaces' names '" + name + "', which " + diagram_path + " does not have");
    blocks.push_back(block);
  }
  return blocks;
}

void check_rig_bindings(const hwio::RigSpec& rig, const CompiledDiagram& compiled, const std::vector<int>& replaced) {
  const Diagram& diagram = compiled.diagram();
  std::vector<char> is_replaced(diagram.num_blocks(), 0);
  for (int b : replaced) is_replaced[b] = 1;
  auto bound = [](const std::vector<hwio::RigChannelSpec>& channels, const std::string& block, const std::string& port,
                  int element) {
    for (const auto& c : channels)
      if (c.block == block && c.port == port && c.element == element) return true;
    return false;
  };
  const SourceLocation where{rig.file, 0, 0};
  for (int b = 0; b < diagram.num_blocks(); ++b) {
    const Block& block = diagram.block(b);
    for (int p = 0; p < static_cast<int>(block.inputs().size()); ++p) {
      const SignalSource& source = diagram.source(b, p);
      if (source.block < 0 || is_replaced[b] == is_replaced[source.block]) continue;
      const Block& from = diagram.block(source.block);
      const std::string& output = from.outputs()[source.port].name;
      if (is_replaced[source.block]) {
        for (int i = source.offset; i < source.offset + source.width; ++i)
          if (!bound(rig.sensors, from.name(), output, i))
            throw UserError(where, block.name() + "." + block.inputs()[p].name + " reads " + from.name() + "." + output +
                                       "[" + std::to_string(i) + "], which the hardware replaces, but no sensor "
                                       "channel measures it");
      } else {
        for (int i = 0; i < source.width; ++i)
          if (!bound(rig.actuators, block.name(), block.inputs()[p].name, i))
            throw UserError(where, from.name() + "." + output + " drives " + block.name() + "." +
                                       block.inputs()[p].name + "[" + std::to_string(i) +
                                       "], which the hardware replaces, but no actuator channel sends it");
      }
    }
  }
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
