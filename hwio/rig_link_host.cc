// The host end of a rig link (`rigflow rt`): see rig_link.h.
#include "hwio/rig_link.h"

#include <chrono>
#include <sstream>
#include <thread>

#include "hwio/rig_link_common.h"

namespace rigflow::hwio {

using link::channel_count;
using link::kReceiveBytes;
using link::to_raw;
using link::to_value;

HostLink::HostLink(const RigSpec& rig, const CompiledDiagram& compiled, Transport& transport, double period)
    : rig_(rig), transport_(transport), period_(period > 0 ? period : rig.period), interlocks_(rig, period_) {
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
  asked_.assign(rig.actuators.size(), 0.0);
  count_ = channel_count(rig.actuators);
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
      const int channels = channel_values(frame);
      for (std::size_t s = 0; s < rig_.sensors.size(); ++s) {
        if (rig_.sensors[s].channel >= channels) continue;
        const std::int32_t raw = frame.values[rig_.sensors[s].channel];
        if (raw != last_raw_[s] || raw_changed_[s] == 0) raw_changed_[s] = now;
        last_raw_[s] = raw;
        sensor_values_[s] = to_value(rig_.sensors[s], raw);
      }
      rig_flags_ = frame.flags;
      applied_ = applied_command(frame);
      rig_tick_ = rig_tick(frame);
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

bool HostLink::read_inputs(std::int64_t tick, double) {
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
  if (!interlocks_.check_sensors(tick, sensor_values_.data())) {
    failure_ = interlocks_.message();
    return false;
  }
  for (std::size_t s = 0; s < sensor_offsets_.size(); ++s) signals_[sensor_offsets_[s]] = sensor_values_[s];
  inputs_ok_ = true;
  return true;
}

bool HostLink::write_outputs(std::int64_t tick, double) {
  if (!interlocks_.armed()) {  // the diagram runs, but the rig gets safe, unarmed commands
    for (std::size_t a = 0; a < rig_.actuators.size(); ++a)
      command_values_[a] = last_command_[a] = rig_.actuators[a].safe;
    send(command_values_.data(), 0);
    return step_twin(tick);
  }
  for (std::size_t a = 0; a < actuator_offsets_.size(); ++a) {
    const RigChannelSpec& channel = rig_.actuators[a];
    asked_[a] = signals_[actuator_offsets_[a]];
    command_values_[a] = last_command_[a] = apply_envelope(channel, asked_[a], last_command_[a], period_);
  }
  // On a stop here the log shows the clipped commands of this tick; the executor sends safe ones.
  if (!interlocks_.account_commands(tick, asked_.data(), command_values_.data())) {
    failure_ = interlocks_.message();
    return false;
  }
  send(command_values_.data(), flags::kArmed);
  return step_twin(tick);
}

// The twin is fed what the rig was sent: the safe values while unarmed, the envelope's output
// while armed.
bool HostLink::step_twin(std::int64_t tick) {
  if (!twin_ || twin_->step(tick, sensor_values_.data(), command_values_.data(), interlocks_.armed())) return true;
  failure_ = twin_->stop_message();
  return false;
}

void HostLink::write_safe_outputs() {
  for (std::size_t a = 0; a < rig_.actuators.size(); ++a)
    command_values_[a] = last_command_[a] = rig_.actuators[a].safe;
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
                           "rig.sequence", "rig.tick", "rig.applied", "rig.command_sequence", "rig.armed"})
    columns.push_back(name);
  if (twin_)
    for (const auto& name : twin_->log_columns()) columns.push_back(name);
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
  values[at++] = static_cast<double>(rig_tick_);        // the rig's tick it was made at, -1: not said
  values[at++] = static_cast<double>(applied_);          // the command it says the rig applied
  values[at++] = static_cast<double>(sequence_);         // the command frame this tick sent
  values[at++] = interlocks_.armed() ? 1.0 : 0.0;
  if (twin_) twin_->fill_log_columns(values + at);
}

}  // namespace rigflow::hwio
