// Shared by `rigflow rt` and `rigflow rig-emulator`: compiling a diagram with the hwio blocks,
// executor options from a rig file, and stopping on SIGINT/SIGTERM.
#pragma once

#include <memory>
#include <string>

#include "framework/compiled_diagram.h"
#include "framework/realtime/realtime_executor.h"
#include "hwio/rig_file.h"

namespace rigflow::cli {

// Loads, builds (standard + hwio blocks) and compiles; on the rig, hwio blocks pass through.
std::unique_ptr<CompiledDiagram> compile_for_rig(const std::string& path, bool on_rig);
realtime::RealtimeOptions realtime_options(const hwio::RigSpec& rig, double period, double duration, int cpu,
                                           bool no_realtime);
// Blocks SIGINT and SIGTERM in this thread and every thread it starts later.
void block_stop_signals();
// Waits while the executor runs; on SIGINT/SIGTERM asks it to stop. True if a signal came.
bool wait_running(realtime::RealtimeExecutor& executor);

}  // namespace rigflow::cli
