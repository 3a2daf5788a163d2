#include "hwio/rig_link.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "framework/values.h"

namespace rigflow::hwio {
namespace {

constexpr std::size_t kReceiveBytes = 2048;

double to_value(const RigChannelSpec& channel, std::int32_t raw) { return raw * channel.scale + channel.offset; }
std::int32_t to_raw(const RigChannelSpec& channel, double value) {
  const double raw = std::round((value - channel.offset) / channel.scale);
  return static_cast<std::int32_t>(std::clamp(raw, -2147483648.0, 2147483647.0));
}

int block_of(const CompiledDiagram& compiled, const RigChannelSpec& channel) {
  const int block = compiled.diagram().block_index(channel.block);
  if (block < 0) throw UserError(channel.where, "the diagram has no block '" + channel.block + "'");
  return block;
}

std::uint8_t channel_count(const RigSpec& rig, const std::vector<RigChannelSpec>& channels) {
  int count = 0;
  for (const auto& channel : channels) count = std::max(count, channel.channel + 1);
  (void)rig;
  return static_cast<std::uint8_t>(count);
}

}  // namespace

std::int64_t monotonic_nanoseconds() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

int output_signal_offset(const CompiledDiagram& compiled, const RigChannelSpec& channel) {
  const int block = block_of(compiled, channel);
  const Block& b = compiled.diagram().block(block);
  const int port = b.output_index(channel.port);
  if (port < 0) throw UserError(channel.where, "block '" + channel.block + "' has no output '" + channel.port + "'");
  if (channel.element >= b.outputs()[port].width)
    throw UserError(channel.where, "element " + std::to_string(channel.element) + " is beyond the width " +
                                       std::to_string(b.outputs()[port].width) + " of " + channel.block + "." +
                                       channel.port);
  return compiled.output_offset(block, port) + channel.element;
}

int input_source_block(const CompiledDiagram& compiled, const RigChannelSpec& channel) {
  const int block = block_of(compiled, channel);
  const int port = compiled.diagram().block(block).input_index(channel.port);
  if (port < 0) throw UserError(channel.where, "block '" + channel.block + "' has no input '" + channel.port + "'");
  return compiled.diagram().source(block, port).block;
}

int input_source_offset(const CompiledDiagram& compiled, const RigChannelSpec& channel) {
  const int block = block_of(compiled, channel);
  const Block& b = compiled.diagram().block(block);
  const int port = b.input_index(channel.port);
  if (port < 0) throw UserError(channel.where, "block '" + channel.block + "' has no input '" + channel.port + "'");
  const SignalSource& source = compiled.diagram().source(block, port);
  if (channel.element >= source.width)
    throw UserError(channel.where, "element " + std::to_string(channel.element) + " is beyond the width of " +
                                       channel.block + "." + channel.port);
  return compiled.output_offset(source.block, source.port) + source.offset + channel.element;
}

std::string channel_name(const RigChannelSpec& channel) {
  return channel.block + "." + channel.port + "[" + std::to_string(channel.element) + "]";
}

std::unique_ptr<Transport> open_transport(const RigTransportSpec& spec, bool firmware_side) {
  if (spec.type == "serial") return std::make_unique<SerialTransport>(spec.device, spec.baud);
  if (firmware_side) {
    if (spec.host_port == 0) throw UserError("the emulator needs the transport's 'host_port' to answer to");
    return std::make_unique<UdpTransport>(spec.port, spec.host_port, spec.host_address, spec.address);
  }
  return std::make_unique<UdpTransport>(spec.host_port, spec.port, spec.address, spec.host_address);
}

// ---------------- host ----------------

HostLink::HostLink(const RigSpec& rig, const CompiledDiagram& compiled, Transport& transport, double period)
    : rig_(rig), transport_(transport), period_(period > 0 ? period : rig.period) {
  for (const auto& channel : rig.sensors) sensor_offsets_.push_back(output_signal_offset(compiled, channel));
  for (const auto& channel : rig.actuators) {
    actuator_offsets_.push_back(input_source_offset(compiled, channel));
    last_command_.push_back(channel.safe);
  }
  sensor_values_.assign(rig.sensors.size(), 0.0);
  last_raw_.assign(rig.sensors.size(), 0);
  raw_changed_.assign(rig.sensors.size(), 0);
  for (const auto& channel : rig.sensors) {
    std::ostringstream stuck;
    stuck << "sensor " << channel.block << "." << channel.port << "[" << channel.element
          << "] is stuck: its raw value has not changed for " << channel.stuck_timeout * 1e3 << " ms";
    stuck_messages_.push_back(stuck.str());
  }
  command_values_.assign(rig.actuators.size(), 0.0);
  count_ = channel_count(rig, rig.actuators);
  std::ostringstream message;
  message << "sensor time-out: no sensor frame from the rig for more than " << rig.sensor_timeout * 1e3 << " ms";
  timeout_message_ = message.str();
}

bool HostLink::receive() {
  std::uint8_t buffer[kReceiveBytes];
  while (true) {
    const long got = transport_.receive(buffer, sizeof(buffer));
    if (got < 0) return false;
    if (got == 0) return true;
    for (long i = 0; i < got; ++i) {
      if (!parser_.push(buffer[i])) continue;
      const Frame& frame = parser_.frame();
      // The rig numbers all its frames in one sequence; a heartbeat only proves the link is up
      // (it is not sensor data: it does not hold off the sensor time-out).
      if (!tracker_.accept(frame.sequence)) continue;
      if (frame.type == FrameType::kHeartbeat) ++heartbeats_received_;
      if (frame.type != FrameType::kSensors) continue;
      const std::int64_t now = monotonic_nanoseconds();
      for (std::size_t s = 0; s < rig_.sensors.size(); ++s) {
        if (rig_.sensors[s].channel >= frame.count) continue;
        const std::int32_t raw = frame.values[rig_.sensors[s].channel];
        if (raw != last_raw_[s] || raw_changed_[s] == 0) raw_changed_[s] = now;
        last_raw_[s] = raw;
        sensor_values_[s] = to_value(rig_.sensors[s], raw);
      }
      rig_flags_ = frame.flags;
      last_sensor_ = now;
      ++frames_;
    }
  }
}

bool HostLink::wait_for_rig(double timeout) {
  const std::int64_t deadline = monotonic_nanoseconds() + static_cast<std::int64_t>(timeout * 1e9);
  while (monotonic_nanoseconds() < deadline) {
    write_safe_outputs();
    if (!receive()) return false;
    if (frames_ > 0) {
      started_ = true;
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

void HostLink::start_heartbeats() {
  if (heartbeat_thread_.joinable()) return;
  heartbeating_.store(true);
  heartbeat_thread_ = std::thread([this] {
    const auto interval = std::chrono::nanoseconds(static_cast<std::int64_t>(rig_.heartbeat * 1e9));
    while (heartbeating_.load()) {
      Frame frame;
      frame.type = FrameType::kHeartbeat;
      frame.sequence = ++sequence_;
      std::uint8_t bytes[kMaxFrameBytes];
      transport_.send(bytes, encode(frame, bytes));
      ++heartbeats_sent_;
      std::this_thread::sleep_for(interval);
    }
  });
}

void HostLink::stop_heartbeats() {
  heartbeating_.store(false);
  if (heartbeat_thread_.joinable()) heartbeat_thread_.join();
}

bool HostLink::read_inputs(std::int64_t, double) {
  inputs_ok_ = false;
  if (!receive()) {
    failure_ = "the link to the rig failed (transport error)";
    return false;
  }
  const std::int64_t now = monotonic_nanoseconds();
  if (!started_) last_sensor_ = now, started_ = true;
  if (static_cast<double>(now - last_sensor_) * 1e-9 > rig_.sensor_timeout) {
    failure_ = timeout_message_.c_str();
    ++timeouts_;
    return false;
  }
  for (std::size_t s = 0; s < rig_.sensors.size(); ++s) {
    const double limit = rig_.sensors[s].stuck_timeout;
    if (limit > 0 && raw_changed_[s] != 0 && static_cast<double>(now - raw_changed_[s]) * 1e-9 > limit) {
      failure_ = stuck_messages_[s].c_str();
      return false;
    }
  }
  if (rig_flags_ & flags::kEmergencyStop) {
    failure_ = "emergency stop on the rig";
    return false;
  }
  for (std::size_t s = 0; s < sensor_offsets_.size(); ++s) signals_[sensor_offsets_[s]] = sensor_values_[s];
  inputs_ok_ = true;
  return true;
}

bool HostLink::write_outputs(std::int64_t, double) {
  for (std::size_t a = 0; a < actuator_offsets_.size(); ++a) {
    const RigChannelSpec& channel = rig_.actuators[a];
    const double value = apply_envelope(channel, signals_[actuator_offsets_[a]], last_command_[a], period_);
    command_values_[a] = last_command_[a] = value;
  }
  send(command_values_.data(), flags::kArmed);
  return true;
}

void HostLink::write_safe_outputs() {
  for (std::size_t a = 0; a < rig_.actuators.size(); ++a) command_values_[a] = last_command_[a] = rig_.actuators[a].safe;
  // Twice: one lost datagram must not leave the actuators armed (the watchdog is the backstop).
  send(command_values_.data(), 0);
  send(command_values_.data(), 0);
}

void HostLink::send(const double* values, std::uint8_t frame_flags) {
  Frame frame;
  frame.type = FrameType::kCommand;
  frame.sequence = ++sequence_;
  frame.flags = frame_flags;
  frame.count = count_;
  for (std::size_t a = 0; a < rig_.actuators.size(); ++a)
    frame.values[rig_.actuators[a].channel] = to_raw(rig_.actuators[a], values[a]);
  std::uint8_t bytes[kMaxFrameBytes];
  transport_.send(bytes, encode(frame, bytes));
}

std::vector<std::string> HostLink::log_columns() const {
  std::vector<std::string> columns;
  for (const auto& channel : rig_.sensors)
    columns.push_back("rig.sensor." + channel_name(channel));
  for (const auto& channel : rig_.actuators)
    columns.push_back("rig.command." + channel_name(channel));
  for (const char* name : {"rig.frames", "rig.crc_errors", "rig.lost", "rig.sensor_age", "rig.inputs_ok",
                           "rig.sequence"})
    columns.push_back(name);
  return columns;
}

void HostLink::fill_log_columns(double* values) const {
  std::size_t at = 0;
  for (double value : sensor_values_) values[at++] = value;
  for (double value : command_values_) values[at++] = value;
  values[at++] = static_cast<double>(frames_);
  values[at++] = static_cast<double>(parser_.crc_errors());
  values[at++] = static_cast<double>(tracker_.lost());
  values[at++] = static_cast<double>(monotonic_nanoseconds() - last_sensor_) * 1e-9;
  values[at++] = inputs_ok_ ? 1.0 : 0.0;
  values[at++] = static_cast<double>(tracker_.last());  // the last sensor frame accepted
}

// ---------------- firmware (emulated) ----------------

FirmwareLink::FirmwareLink(const RigSpec& rig, const CompiledDiagram& plant, Transport& transport, FaultSpec faults)
    : rig_(rig), transport_(transport), faults_(faults), random_(faults.seed) {
  for (const auto& channel : rig.sensors) sensor_offsets_.push_back(output_signal_offset(plant, channel));
  for (const auto& channel : rig.actuators) actuator_offsets_.push_back(input_source_offset(plant, channel));
  count_ = channel_count(rig, rig.sensors);
  if (faults.cut_every > 0) cut_window_ = FaultWindow::recurring(faults.cut_every, faults.cut_length);
  else if (faults.cut_after >= 0) cut_window_ = FaultWindow::once(faults.cut_after, faults.cut_length);
  if (faults.hold_every > 0) hold_window_ = FaultWindow::recurring(faults.hold_every, faults.hold_length);
  // Room for every frame a delay or a hold keeps back (a full queue drops, and counts, the frame).
  const double held = std::max(faults.delay, faults.hold_length);
  pending_.resize(static_cast<std::size_t>(std::ceil(held / rig.period)) + 8);
}

void FirmwareLink::bind(Workspace& workspace) {
  signals_ = workspace.signals.data();
  apply_safe();
}

void FirmwareLink::apply_safe() {
  for (std::size_t a = 0; a < actuator_offsets_.size(); ++a) signals_[actuator_offsets_[a]] = rig_.actuators[a].safe;
}

bool FirmwareLink::read_inputs(std::int64_t, double time) {
  if (!initialised_) {  // the run's reset cleared the signals: the actuators start safe
    apply_safe();
    initialised_ = true;
  }
  // Random windows (cut-every, delay-every) hit a live link: they begin once the host has armed.
  cut_now_ = (faults_.cut_every <= 0 || ever_armed_) && cut_window_.active(time, random_);
  std::uint8_t buffer[kReceiveBytes];
  long got;
  while ((got = transport_.receive(buffer, sizeof(buffer))) > 0) {
    if (cut_now_) continue;  // a dead link: everything is lost
    for (long i = 0; i < got; ++i) {
      if (!parser_.push(buffer[i])) continue;
      const Frame& frame = parser_.frame();
      // One sequence for all the host's frames. Any valid one shows the host is there; a
      // heartbeat never feeds the watchdog: only commands keep the actuators armed.
      if (!tracker_.accept(frame.sequence)) continue;
      last_host_frame_ = monotonic_nanoseconds();
      if (frame.type == FrameType::kHeartbeat) ++heartbeats_received_;
      if (frame.type != FrameType::kCommand) continue;
      ++commands_;
      last_command_ = monotonic_nanoseconds();
      armed_ = (frame.flags & flags::kArmed) != 0;
      ever_armed_ = ever_armed_ || armed_;
      tripped_ = false;
      for (std::size_t a = 0; a < actuator_offsets_.size(); ++a) {
        const RigChannelSpec& channel = rig_.actuators[a];
        // The firmware enforces the limits too: it must not trust the host.
        const double value = channel.channel < frame.count ? to_value(channel, frame.values[channel.channel]) : channel.safe;
        signals_[actuator_offsets_[a]] = armed_ ? std::clamp(value, channel.lower, channel.upper) : channel.safe;
      }
    }
  }
  // The watchdog: commands stopped for too long -> actuators safe until the next command.
  if (armed_ && static_cast<double>(monotonic_nanoseconds() - last_command_) * 1e-9 > rig_.watchdog) {
    apply_safe();
    armed_ = false;
    tripped_ = true;
    ++watchdog_trips_;
  }
  return true;
}

void FirmwareLink::transmit(const std::uint8_t* bytes, std::size_t size) {
  if (random_.chance(faults_.corrupt)) {
    // One bit flipped past the header: the CRC must catch it (the header's count stays right,
    // so the receiver sees exactly one bad frame).
    std::uint8_t copy[kMaxFrameBytes];
    std::copy(bytes, bytes + size, copy);
    copy[kHeaderBytes + (random_.next() % (size - kHeaderBytes))] ^= 0x10;
    ++corrupted_;
    transport_.send(copy, size);
    return;
  }
  transport_.send(bytes, size);
  if (random_.chance(faults_.duplicate)) {
    transport_.send(bytes, size);
    ++duplicated_;
  }
}

bool FirmwareLink::write_outputs(std::int64_t, double time) {
  if (cut_now_) return true;
  // No host heard from for a watchdog time: nothing to stream to; a heartbeat every
  // rig.heartbeat s tells a host that connects that the rig is there.
  const std::int64_t clock = monotonic_nanoseconds();
  host_present_ = last_host_frame_ != 0 && static_cast<double>(clock - last_host_frame_) * 1e-9 <= rig_.watchdog;
  if (!host_present_) {
    if (last_heartbeat_ == 0 || static_cast<double>(clock - last_heartbeat_) * 1e-9 >= rig_.heartbeat) {
      Frame heartbeat;
      heartbeat.type = FrameType::kHeartbeat;
      heartbeat.sequence = ++sequence_;
      heartbeat.flags = tripped_ ? flags::kWatchdogTripped : 0;
      std::uint8_t bytes[kMaxFrameBytes];
      transmit(bytes, encode(heartbeat, bytes));
      last_heartbeat_ = clock;
      ++heartbeats_sent_;
    }
    return true;
  }
  Frame frame;
  frame.type = FrameType::kSensors;
  frame.sequence = ++sequence_;
  frame.flags = static_cast<std::uint8_t>((armed_ ? flags::kArmed : 0) | (tripped_ ? flags::kWatchdogTripped : 0));
  frame.count = count_;
  for (std::size_t s = 0; s < sensor_offsets_.size(); ++s) {
    const RigChannelSpec& channel = rig_.sensors[s];
    double value = signals_[sensor_offsets_[s]];
    if (channel.channel == faults_.stuck_channel && time >= faults_.stuck_after) value = faults_.stuck_value;
    frame.values[channel.channel] = to_raw(channel, value);
  }
  const std::int64_t now = monotonic_nanoseconds();
  holding_ = ever_armed_ && hold_window_.active(time, random_);
  const bool in_gap = faults_.gap_at >= 0 && time >= faults_.gap_at && time < faults_.gap_at + faults_.gap_length;
  const bool drop = random_.chance(faults_.drop) || in_gap;
  if (drop) ++dropped_;
  if (faults_.delay <= 0 && !holding_ && pending_tail_ == pending_head_) {
    if (drop) return true;
    std::uint8_t bytes[kMaxFrameBytes];
    transmit(bytes, encode(frame, bytes));
    return true;
  }
  if (!drop) {
    const std::size_t next = (pending_head_ + 1) % pending_.size();
    if (next != pending_tail_) {  // a full queue drops the frame, as a congested link would
      Pending& slot = pending_[pending_head_];
      slot.release = now + static_cast<std::int64_t>(faults_.delay * 1e9);
      slot.size = encode(frame, slot.bytes);
      pending_head_ = next;
    } else {
      ++dropped_;
    }
  }
  // A hold keeps everything back; when it ends, the held frames leave at once (late).
  while (!holding_ && pending_tail_ != pending_head_ && pending_[pending_tail_].release <= now) {
    transmit(pending_[pending_tail_].bytes, pending_[pending_tail_].size);
    pending_tail_ = (pending_tail_ + 1) % pending_.size();
  }
  return true;
}

void FirmwareLink::write_safe_outputs() { apply_safe(); }

std::vector<std::string> FirmwareLink::log_columns() const {
  std::vector<std::string> columns;
  for (const auto& channel : rig_.actuators)
    columns.push_back("firmware.applied." + channel.block + "." + channel.port + "[" + std::to_string(channel.element) + "]");
  for (const char* name : {"firmware.armed", "firmware.watchdog_trips", "firmware.commands", "firmware.sequence",
                           "firmware.dropped", "firmware.corrupted", "firmware.duplicated", "firmware.holding",
                           "firmware.cut"})
    columns.push_back(name);
  return columns;
}

void FirmwareLink::fill_log_columns(double* values) const {
  std::size_t at = 0;
  for (int offset : actuator_offsets_) values[at++] = signals_[offset];
  values[at++] = armed_ ? 1.0 : 0.0;
  values[at++] = static_cast<double>(watchdog_trips_);
  values[at++] = static_cast<double>(commands_);
  values[at++] = static_cast<double>(sequence_);  // of the last sensor frame made
  values[at++] = static_cast<double>(dropped_);
  values[at++] = static_cast<double>(corrupted_);
  values[at++] = static_cast<double>(duplicated_);
  values[at++] = holding_ ? 1.0 : 0.0;
  values[at++] = cut_now_ ? 1.0 : 0.0;
}

}  // namespace rigflow::hwio
