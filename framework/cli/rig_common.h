// Shared by `rigflow rt`, `rigflow replay` and `rigflow rig-emulator`: compiling a diagram
// for a rig, executor options from a rig file, and stopping on SIGINT/SIGTERM.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/realtime/realtime_executor.h"
#include "hwio/rig_file.h"

namespace rigflow::cli {

// The controller's side (`rigflow rt`, `rigflow replay`): loads and builds the diagram for the
// rig (standard + hwio blocks, BuildOptions::on_rig: hwio blocks pass through), binds it to
// the rig file (hwio::bind_rig: the replaced blocks, every boundary signal on a channel) and
// compiles it with the replaced blocks known.
// `overlays`: framework/overlay.h.
std::unique_ptr<CompiledDiagram> compile_for_rig(const std::string& path, const hwio::RigSpec& rig,
                                                 const std::vector<std::string>& overlays = {});
// `rt --twin`'s model (hwio/rig_twin.h): the same diagram built as offline (the sensor blocks
// model their sensors) and compiled with every block replaced but those the rig replaces.
std::unique_ptr<CompiledDiagram> compile_twin(const std::string& path, const hwio::RigSpec& rig,
                                              const std::vector<std::string>& overlays = {});
// The emulator's plant: built as offline (hwio blocks model their devices) and compiled with the
// blocks that feed the actuator ports replaced by the commands from the host.
std::unique_ptr<CompiledDiagram> compile_for_emulator(const std::string& path, const hwio::RigSpec& rig);
realtime::RealtimeOptions realtime_options(const hwio::RigSpec& rig, double period, double duration, int cpu,
                                           bool no_realtime);
// Blocks SIGINT and SIGTERM in this thread and every thread it starts later.
void block_stop_signals();
// Waits while the executor runs; on SIGINT/SIGTERM asks it to stop. True if a signal came.
// `each_poll`, if given, is called every 20 ms meanwhile (on this thread).
bool wait_running(realtime::RealtimeExecutor& executor, const std::function<void()>& each_poll = {});

}  // namespace rigflow::cli
