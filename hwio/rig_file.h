// The rig file (docs/rig.md): how a diagram meets the hardware. The transport, which diagram
// blocks the hardware replaces, the channels and their scaling, a mandatory safety envelope
// per actuator, the firmware watchdog and the sensor time-out. Errors are placed at
// FILE:LINE:COL like the diagram's.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "framework/error.h"
#include "framework/units.h"

namespace rigflow::hwio {

struct RigTransportSpec {
  std::string type;                  // "udp" or "serial"
  std::string device;                // serial
  int baud = 115200;                 // serial
  std::string address = "127.0.0.1"; // udp: the firmware's address
  int port = 0;                      // udp: the firmware's port
  int host_port = 0;                 // udp: the host's own port (0: any free port)
  std::string host_address = "127.0.0.1";
};

// One channel: a port element of the diagram and its raw <-> SI scaling, value = raw * scale + offset.
struct RigChannelSpec {
  int channel = 0;         // index in the frame's values
  std::string block, port; // `block.port[element]`
  int element = 0;
  double scale = 1.0, offset = 0.0;
  // Actuators only: the safety envelope.
  double lower = 0.0, upper = 0.0;  // limits, SI
  double rate_limit = std::numeric_limits<double>::infinity();  // SI per second
  double safe = 0.0;                // value when disarmed, on a fault, on the watchdog
  // Sensors only: a raw value unchanged for longer than this is a stuck sensor (0: no check).
  double stuck_timeout = 0.0;
  // Sensors only, the interlock: while armed, a value outside [lowest, highest] is a safety
  // stop (±inf: no limit). `name`: how arm_when refers to the sensor ("" : it cannot).
  double lowest = -std::numeric_limits<double>::infinity();
  double highest = std::numeric_limits<double>::infinity();
  std::string name;
  SourceLocation where;
  // Raw values are plain counts, so scale, offset, limits and safe are all in the port's unit.
  // The first of them written with a unit (`scale: 1e-6 rad`) gives it; bind_rig checks it
  // against the port's unit. nullopt: all bare.
  std::optional<Dimension> unit;
  std::string unit_key, unit_text;  // which value gave it, as written
  SourceLocation unit_where;
};

// `arm_when`: the host sends safe, unarmed commands until `condition` (over the sensors'
// names, GuardProgram's syntax) has held for `dwell` s. Empty: arm at the first sensor frame.
struct RigArmCondition {
  std::string condition;
  SourceLocation where;  // of the condition's text
  double dwell = 0.0;
  bool disarm_when_lost = false;  // armed and the condition fails: safety stop
};

// `twin:` (used by `rigflow rt --twin`, hwio/rig_twin.h): when the model beside the rig is put
// back on the measured state, and the residuals that warn or stop.
struct RigTwinAlarm {
  int sensor = -1;       // index into RigSpec::sensors, found by the sensor's `name`
  double above = 0.0;    // |measured - modelled| above this (the channel's unit) ...
  double duration = 0.0; // ... for longer than this (s) raises the alarm
  bool stop = false;     // false: a warning; true: safe values and stop
  SourceLocation where;
};
struct RigTwinSpec {
  double resync = 0.0;  // s between resets of the model to the measured state; 0: never
  SourceLocation resync_where;
  // Ticks between a command leaving the host and acting on the rig (a firmware applies what
  // arrived during its last period at its next tick): the model acts on commands this much later.
  int command_delay = 0;
  std::vector<RigTwinAlarm> alarms;
};

struct RigSpec {
  std::string file;
  std::string name;
  RigTransportSpec transport;
  double period = 1e-3;
  std::vector<std::string> replaces;   // diagram blocks the hardware replaces (host side)
  std::vector<RigChannelSpec> sensors;    // firmware -> host: outputs of replaced blocks
  std::vector<RigChannelSpec> actuators;  // host -> firmware: inputs of replaced blocks
  double watchdog = 0.05;        // firmware: actuators safe when no command for this long (s)
  double sensor_timeout = 0.01;  // host: safe state and stop when no sensor frame for this long (s)
  // Either side with nothing else to send sends a heartbeat frame this often (s). The
  // firmware streams sensor frames only while a host frame arrived within `watchdog`.
  double heartbeat = 0.02;
  int max_consecutive_overruns = 10;
  RigArmCondition arm_when;
  // Host: an actuator clipped by its envelope for longer than this is a safety stop (s).
  double max_saturated = std::numeric_limits<double>::infinity();
  RigTwinSpec twin;
};

// The host's safety envelope for one actuator command: a non-finite value becomes the safe
// value, then the limits apply, then the rate limit relative to `last`, the command sent one
// `period` earlier. Shared by the host link and replay, so both clip identically.
double apply_envelope(const RigChannelSpec& channel, double value, double last, double period);

// Reads and checks a rig file. Throws UserError.
RigSpec load_rig_file(const std::string& path);
RigSpec load_rig_text(const std::string& text, const std::string& file);

}  // namespace rigflow::hwio
