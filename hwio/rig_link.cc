#include "hwio/rig_link.h"

#include <time.h>

#include <algorithm>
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

std::unique_ptr<Transport> open_transport(const RigTransportSpec& spec, bool firmware_side) {
  if (spec.type == "serial") return std::make_unique<SerialTransport>(spec.device, spec.baud);
  if (firmware_side) {
    if (spec.host_port == 0) throw UserError("the emulator needs the transport's 'host_port' to answer to");
    return std::make_unique<UdpTransport>(spec.port, spec.host_port, spec.host_address, spec.address);
  }
  return std::make_unique<UdpTransport>(spec.host_port, spec.port, spec.address, spec.host_address);
}

// ---------------- host ----------------

HostLink::HostLink(const RigSpec& rig, const CompiledDiagram& compiled, Transport& transport)
    : rig_(rig), transport_(transport) {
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
      if (frame.type != FrameType::kSensors || !tracker_.accept(frame.sequence)) continue;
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

bool HostLink::read_inputs(std::int64_t, double) {
  if (!receive()) {
    failure_ = "the link to the rig failed (transport error)";
    return false;
  }
  const std::int64_t now = monotonic_nanoseconds();
  if (!started_) last_sensor_ = now, started_ = true;
  if (static_cast<double>(now - last_sensor_) * 1e-9 > rig_.sensor_timeout) {
    failure_ = timeout_message_.c_str();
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
  return true;
}

bool HostLink::write_outputs(std::int64_t, double) {
  for (std::size_t a = 0; a < actuator_offsets_.size(); ++a) {
    const RigChannelSpec& channel = rig_.actuators[a];
    double value = signals_[actuator_offsets_[a]];
    if (!std::isfinite(value)) value = channel.safe;
    // The safety envelope: limits, then the rate limit relative to the last command sent.
    value = std::clamp(value, channel.lower, channel.upper);
    const double step = channel.rate_limit * rig_.period;
    value = std::clamp(value, last_command_[a] - step, last_command_[a] + step);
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
    columns.push_back("rig.sensor." + channel.block + "." + channel.port + "[" + std::to_string(channel.element) + "]");
  for (const auto& channel : rig_.actuators)
    columns.push_back("rig.command." + channel.block + "." + channel.port + "[" + std::to_string(channel.element) + "]");
  for (const char* name : {"rig.frames", "rig.crc_errors", "rig.lost", "rig.sensor_age"}) columns.push_back(name);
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
}

// ---------------- faults ----------------

FaultSpec parse_faults(const std::string& text) {
  FaultSpec faults;
  std::stringstream items(text);
  std::string item;
  Scope scope;
  const SourceLocation where{"--fault", 0, 0};
  while (std::getline(items, item, ',')) {
    if (item.empty()) continue;
    const auto equals = item.find('=');
    if (equals == std::string::npos) throw UserError("--fault: '" + item + "' is not key=value");
    const std::string key = item.substr(0, equals), value = item.substr(equals + 1);
    auto number = [&](const std::string& t) { return evaluate_scalar(t, scope, where); };
    if (key == "drop") faults.drop = number(value);
    else if (key == "corrupt") faults.corrupt = number(value);
    else if (key == "duplicate") faults.duplicate = number(value);
    else if (key == "delay") faults.delay = number(value);
    else if (key == "cut") faults.cut_after = number(value);
    else if (key == "gap") {
      // gap=TIME:LENGTH
      const auto colon = value.find(':');
      if (colon == std::string::npos) throw UserError("--fault: gap=TIME:LENGTH");
      faults.gap_at = number(value.substr(0, colon));
      faults.gap_length = number(value.substr(colon + 1));
    }
    else if (key == "seed") faults.seed = static_cast<std::uint64_t>(number(value));
    else if (key == "stuck") {
      // stuck=CHANNEL:VALUE[@TIME]
      const auto colon = value.find(':');
      if (colon == std::string::npos) throw UserError("--fault: stuck=CHANNEL:VALUE[@TIME]");
      const auto at = value.find('@', colon);
      faults.stuck_channel = static_cast<int>(number(value.substr(0, colon)));
      faults.stuck_value = number(value.substr(colon + 1, at == std::string::npos ? std::string::npos : at - colon - 1));
      if (at != std::string::npos) faults.stuck_after = number(value.substr(at + 1));
    } else {
      throw UserError("--fault: unknown fault '" + key + "'" +
                      did_you_mean(key, {"drop", "corrupt", "duplicate", "delay", "cut", "gap", "stuck", "seed"}));
    }
  }
  for (double p : {faults.drop, faults.corrupt, faults.duplicate})
    if (p < 0 || p > 1) throw UserError("--fault: a probability must lie in [0, 1]");
  return faults;
}

// ---------------- firmware (emulated) ----------------

FirmwareLink::FirmwareLink(const RigSpec& rig, const CompiledDiagram& plant, Transport& transport, FaultSpec faults)
    : rig_(rig), transport_(transport), faults_(faults), random_state_(faults.seed * 0x9E3779B97F4A7C15ULL + 1) {
  for (const auto& channel : rig.sensors) sensor_offsets_.push_back(output_signal_offset(plant, channel));
  for (const auto& channel : rig.actuators) actuator_offsets_.push_back(input_source_offset(plant, channel));
  count_ = channel_count(rig, rig.sensors);
  const auto queued = static_cast<std::size_t>(std::ceil(faults.delay / rig.period)) + 8;
  pending_.resize(queued);
}

void FirmwareLink::bind(Workspace& workspace) {
  signals_ = workspace.signals.data();
  apply_safe();
}

void FirmwareLink::apply_safe() {
  for (std::size_t a = 0; a < actuator_offsets_.size(); ++a) signals_[actuator_offsets_[a]] = rig_.actuators[a].safe;
}

bool FirmwareLink::chance(double probability) {
  if (probability <= 0) return false;
  random_state_ ^= random_state_ << 13;  // xorshift64: deterministic for a given seed
  random_state_ ^= random_state_ >> 7;
  random_state_ ^= random_state_ << 17;
  return static_cast<double>(random_state_ >> 11) * 0x1.0p-53 < probability;
}

bool FirmwareLink::read_inputs(std::int64_t, double time) {
  if (!initialised_) {  // the run's reset cleared the signals: the actuators start safe
    apply_safe();
    initialised_ = true;
  }
  const bool cut = faults_.cut_after >= 0 && time >= faults_.cut_after;
  std::uint8_t buffer[kReceiveBytes];
  long got;
  while ((got = transport_.receive(buffer, sizeof(buffer))) > 0) {
    if (cut) continue;  // a dead link: everything is lost
    for (long i = 0; i < got; ++i) {
      if (!parser_.push(buffer[i])) continue;
      const Frame& frame = parser_.frame();
      if (frame.type != FrameType::kCommand || !tracker_.accept(frame.sequence)) continue;
      ++commands_;
      last_command_ = monotonic_nanoseconds();
      armed_ = (frame.flags & flags::kArmed) != 0;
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
  if (chance(faults_.corrupt)) {
    std::uint8_t copy[kMaxFrameBytes];
    std::copy(bytes, bytes + size, copy);
    copy[kHeaderBytes + (random_state_ % (size - kHeaderBytes))] ^= 0x10;
    ++corrupted_;
    transport_.send(copy, size);
    return;
  }
  transport_.send(bytes, size);
  if (chance(faults_.duplicate)) transport_.send(bytes, size);
}

bool FirmwareLink::write_outputs(std::int64_t, double time) {
  if (faults_.cut_after >= 0 && time >= faults_.cut_after) return true;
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
  const bool in_gap = faults_.gap_at >= 0 && time >= faults_.gap_at && time < faults_.gap_at + faults_.gap_length;
  const bool drop = chance(faults_.drop) || in_gap;
  if (drop) ++dropped_;
  if (faults_.delay <= 0) {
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
  while (pending_tail_ != pending_head_ && pending_[pending_tail_].release <= now) {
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
  for (const char* name : {"firmware.armed", "firmware.watchdog_trips", "firmware.commands"}) columns.push_back(name);
  return columns;
}

void FirmwareLink::fill_log_columns(double* values) const {
  std::size_t at = 0;
  for (int offset : actuator_offsets_) values[at++] = signals_[offset];
  values[at++] = armed_ ? 1.0 : 0.0;
  values[at++] = static_cast<double>(watchdog_trips_);
  values[at++] = static_cast<double>(commands_);
}

}  // namespace rigflow::hwio
