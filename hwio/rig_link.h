// The two ends of a rig link, as RealtimeIo implementations for the real-time executor.
// HostLink is the controller's side (`rigflow rt`): it receives sensor frames, writes the
// scaled values into the outputs of the blocks the hardware replaces, and sends the actuator
// commands, clipped to the safety envelope. FirmwareLink is what the rig's firmware does,
// used by the rig emulator: it applies commands to the simulated plant, runs the watchdog,
// sends the plant's sensor values, and injects faults on request.
// The ends live in rig_link_host.cc and rig_link_firmware.cc; what they share in rig_link.cc
// and rig_link_common.h.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <string>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/realtime/realtime_executor.h"
#include "hwio/faults.h"
#include "hwio/interlocks.h"
#include "hwio/protocol.h"
#include "hwio/rig_file.h"
#include "hwio/rig_twin.h"
#include "hwio/transport.h"

namespace rigflow::hwio {

// Signal offset of a sensor channel's port (an output element) / of the signal feeding an
// actuator channel's port (an input element). Throws UserError at the channel.
int output_signal_offset(const CompiledDiagram& compiled, const RigChannelSpec& channel);
int input_source_offset(const CompiledDiagram& compiled, const RigChannelSpec& channel);

// "block.port[element]": how logs name a channel (rig.sensor.NAME, rig.command.NAME).
std::string channel_name(const RigChannelSpec& channel);

// The host end opens the firmware's address; the firmware end (the emulator) binds it.
std::unique_ptr<Transport> open_transport(const RigTransportSpec& spec, bool firmware_side);

std::int64_t monotonic_nanoseconds();

class HostLink : public realtime::RealtimeIo {
 public:
  // `period`: the loop's period (the rate limit's time step); 0: the rig file's.
  HostLink(const RigSpec& rig, const CompiledDiagram& compiled, Transport& transport, double period = 0);
  void bind(Workspace& workspace) override { signals_ = workspace.signals.data(); }
  bool read_inputs(std::int64_t tick, double time) override;
  bool write_outputs(std::int64_t tick, double time) override;
  void write_safe_outputs() override;
  const char* failure_message() const override { return failure_; }
  std::vector<std::string> log_columns() const override;
  void fill_log_columns(double* values) const override;

  // Before arming: sends safe commands and waits up to `timeout` s for the first sensor frame.
  bool wait_for_rig(double timeout);
  // Between arming and the loop's first tick the host has nothing to send: a thread sends a
  // heartbeat every rig.heartbeat s, so the firmware keeps streaming. Stop it (from the loop's
  // begin hook) before the loop sends anything; the destructor stops it too.
  void start_heartbeats();
  void stop_heartbeats();
  ~HostLink() override { stop_heartbeats(); }
  long heartbeats_sent() const { return heartbeats_sent_; }
  long heartbeats_received() const { return heartbeats_received_; }
  long frames_received() const { return frames_; }
  long crc_errors() const { return parser_.crc_errors(); }
  long frames_lost() const { return tracker_.lost(); }
  long duplicates() const { return tracker_.duplicates(); }
  long sensor_timeouts() const { return timeouts_; }
  // The model beside the rig (`rt --twin`, hwio/rig_twin.h), stepped by write_outputs with the
  // commands sent; before the executor is made (the twin adds log columns). Not owned.
  void attach_twin(RigTwin* twin) { twin_ = twin; }
  // arm_when, the sensor limits and the saturation accounting (hwio/interlocks.h).
  Interlocks& interlocks() { return interlocks_; }
  const Interlocks& interlocks() const { return interlocks_; }

 private:
  bool receive();  // drains the transport; false on a transport error
  bool step_twin(std::int64_t tick);  // false: a twin alarm that stops
  void send(const double* values, std::uint8_t flags);

  const RigSpec& rig_;
  Transport& transport_;
  double period_;
  std::vector<int> sensor_offsets_, actuator_offsets_;
  std::vector<double> sensor_values_, command_values_, last_command_;
  std::vector<double> asked_;  // armed: the diagram's commands before the envelope
  Interlocks interlocks_;
  RigTwin* twin_ = nullptr;
  bool inputs_ok_ = true;  // logged: false on the tick whose inputs were lost
  std::vector<std::int32_t> last_raw_;         // per sensor: the last raw value ...
  std::vector<std::int64_t> raw_changed_;      // ... and when it last changed
  std::vector<std::string> stuck_messages_;    // prepared: the loop builds no strings
  double* signals_ = nullptr;
  FrameParser parser_;
  SequenceTracker tracker_;
  std::uint16_t sequence_ = 0;
  std::uint8_t count_ = 0;
  std::int64_t last_sensor_ = 0;
  std::uint8_t rig_flags_ = 0;
  long applied_ = -1;  // the last sensors frame's applied command (sequence number); -1: not said
  long long rig_tick_ = -1;  // the last sensors frame's rig tick; -1: not said
  long frames_ = 0, timeouts_ = 0;
  long heartbeats_sent_ = 0, heartbeats_received_ = 0;
  std::thread heartbeat_thread_;
  std::atomic<bool> heartbeating_{false};
  bool started_ = false;
  const char* failure_ = "";
  std::string timeout_message_;
};


class FirmwareLink : public realtime::RealtimeIo {
 public:
  FirmwareLink(const RigSpec& rig, const CompiledDiagram& plant, Transport& transport, FaultSpec faults);
  void bind(Workspace& workspace) override;
  bool read_inputs(std::int64_t tick, double time) override;
  bool write_outputs(std::int64_t tick, double time) override;
  void write_safe_outputs() override;
  std::vector<std::string> log_columns() const override;
  void fill_log_columns(double* values) const override;

  long watchdog_trips() const { return watchdog_trips_; }
  long commands_received() const { return commands_; }
  long frames_dropped() const { return dropped_; }
  long frames_corrupted() const { return corrupted_; }
  long frames_duplicated() const { return duplicated_; }
  long holds() const { return hold_window_.windows_begun(); }  // sensor frames held back (delay-every)
  long cuts() const { return cut_window_.windows_begun(); }
  long crc_errors() const { return parser_.crc_errors(); }
  long heartbeats_sent() const { return heartbeats_sent_; }
  long heartbeats_received() const { return heartbeats_received_; }
  bool host_present() const { return host_present_; }

 private:
  void apply_safe();
  void transmit(const std::uint8_t* bytes, std::size_t size);

  const RigSpec& rig_;
  Transport& transport_;
  FaultSpec faults_;
  std::vector<int> sensor_offsets_, actuator_offsets_;
  double* signals_ = nullptr;
  FrameParser parser_;
  SequenceTracker tracker_;
  std::uint16_t sequence_ = 0;
  std::uint8_t count_ = 0;
  bool armed_ = false, tripped_ = false, initialised_ = false;
  std::int64_t last_command_ = 0;
  long applied_ = -1;  // the sequence number of the command frame applied; -1: none (safe values)
  std::int64_t last_host_frame_ = 0, last_heartbeat_ = 0;  // monotonic ns; 0: never
  bool host_present_ = false;
  long heartbeats_sent_ = 0, heartbeats_received_ = 0;
  long watchdog_trips_ = 0, commands_ = 0, dropped_ = 0, corrupted_ = 0, duplicated_ = 0;
  FaultRandom random_;
  FaultWindow cut_window_, hold_window_;
  bool cut_now_ = false, holding_ = false, ever_armed_ = false;
  // Delayed frames: a fixed ring of (release time, bytes).
  struct Pending {
    std::int64_t release = 0;
    std::size_t size = 0;
    std::uint8_t bytes[kMaxFrameBytes] = {};
  };
  std::vector<Pending> pending_;
  std::size_t pending_head_ = 0, pending_tail_ = 0;
};

}  // namespace rigflow::hwio
