// Shared by `rigflow rt` and `rigflow rig-emulator`: compiling a diagram with the hwio blocks,
// executor options from a rig file, and stopping on SIGINT/SIGTERM.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/realtime/realtime_executor.h"
#include "hwio/rig_file.h"

namespace rigflow::cli {

// Loads, builds (standard + hwio blocks) and compiles; on the rig, hwio blocks pass through.
std::unique_ptr<CompiledDiagram> compile_for_rig(const std::string& path, bool on_rig);
realtime::RealtimeOptions realtime_options(const hwio::RigSpec& rig, double period, double duration, int cpu,
                                           bool no_realtime);
// Indices of the blocks the rig file's `replaces` names. Throws UserError for an unknown one.
std::vector<int> replaced_block_indices(const hwio::RigSpec& rig, const CompiledDiagram& compiled,
                                        const std::string& diagram_path);
// What the hardware stands in for must be wired to it: every element of a replaced block's
// output that another block reads must come from a sensor channel, and every input of a
// replaced block that another block computes must go out on an actuator channel. Otherwise
// the controller would read a silent 0 or its command would be dropped: a UserError naming
// the signal.
void check_rig_bindings(const hwio::RigSpec& rig, const CompiledDiagram& compiled, const std::vector<int>& replaced);
// Blocks SIGINT and SIGTERM in this thread and every thread it starts later.
void block_stop_signals();
// Waits while the executor runs; on SIGINT/SIGTERM asks it to stop. True if a signal came.
bool wait_running(realtime::RealtimeExecutor& executor);

}  // namespace rigflow::cli
