// How a diagram meets a rig file, checked before the diagram is compiled: which of its blocks the
// hardware replaces (host side), which blocks stand for the host's commands (the emulator's
// plant), and whether every signal that crosses the boundary goes through a channel. The CLI
// calls these and compiles with the indices they return (CompileOptions::replaced_blocks).
#pragma once

#include <string>
#include <vector>

#include "framework/diagram.h"
#include "hwio/rig_file.h"

namespace rigflow::hwio {

// The blocks the rig file's `replaces` names, checked by check_rig_bindings and
// check_rig_units. Throws UserError
// for a name `diagram_path` does not have, or for a signal the channels do not carry.
std::vector<int> bind_rig(const RigSpec& rig, const Diagram& diagram, const std::string& diagram_path);

// Indices of the blocks `replaces` names. Throws UserError for an unknown one.
std::vector<int> replaced_block_indices(const RigSpec& rig, const Diagram& diagram, const std::string& diagram_path);

// `rt --twin`'s model (hwio/rig_twin.h) simulates exactly the blocks `replaces` names: it is
// compiled with all the others replaced. Their indices. Throws as replaced_block_indices.
std::vector<int> twin_replaced_blocks(const RigSpec& rig, const Diagram& diagram, const std::string& diagram_path);

// What the hardware stands in for must be wired to it: every element of a replaced block's
// output that another block reads must come from a sensor channel, and every input of a
// replaced block that another block computes must go out on an actuator channel. Otherwise
// the controller would read a silent 0 or its command would be dropped: a UserError naming
// the signal.
void check_rig_bindings(const RigSpec& rig, const Diagram& diagram, const std::vector<int>& replaced);

// A channel's values written with a unit (`scale: 1e-6 rad`) must fit the unit of the port it
// binds, where that is known: a sensor's is the replaced block's output, an actuator's the
// input it drives. Throws UserError at the value. Channels naming no such port are skipped
// (the other checks report them).
void check_rig_units(const RigSpec& rig, const Diagram& diagram);

// The emulator's side: the blocks of the plant diagram that feed the actuator channels' ports.
// They stand for the commands that arrive from the host, so the emulator replaces them.
// Throws UserError at a channel whose block or input the diagram does not have.
std::vector<int> command_source_blocks(const RigSpec& rig, const Diagram& plant);

// The emulator's side: the plant diagram's sensor block (encoder_input, rate_gyro_input,
// analog_input) whose input reads the port `channel` names, or -1. The emulator streams that
// block's output on the channel instead of the port's true value, so emulated and offline
// sensing are the same model. Throws UserError at the channel when two sensor blocks read the
// port, or when the block's count is not the channel's scale (the streamed counts would not be
// the block's).
int sensor_model_block(const RigChannelSpec& channel, const Diagram& plant);

}  // namespace rigflow::hwio
