// The firmware end of a rig link, as the rig emulator runs it: see rig_link.h.
#include "hwio/rig_binding.h"
#include "hwio/rig_link.h"
#include "hwio/rig_link_common.h"

namespace rigflow::hwio {

using link::channel_count;
using link::kReceiveBytes;
using link::to_raw;
using link::to_value;

FirmwareLink::FirmwareLink(const RigSpec& rig, const CompiledDiagram& plant, Transport& transport, FaultSpec faults)
    : rig_(rig), transport_(transport), faults_(faults), random_(faults.seed) {
  // A sensor block of the plant reading a channel's port models that sensor: stream its output.
  for (const auto& channel : rig.sensors) {
    const int model = sensor_model_block(channel, plant.diagram());
    sensor_offsets_.push_back(model < 0 ? output_signal_offset(plant, channel) : plant.output_offset(model, 0));
  }
  for (const auto& channel : rig.actuators) actuator_offsets_.push_back(input_source_offset(plant, channel));
  count_ = channel_count(rig.sensors);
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
      applied_ = frame.sequence;  // echoed in the sensors frames from this tick on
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
    applied_ = -1;  // the safe values are no command's: the frames stop naming one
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

bool FirmwareLink::write_outputs(std::int64_t tick, double time) {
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
  // The rig's tick: the executor's, which a late tick that covered k periods advanced by k (its
  // sequence number advances by one), so the host sees the periods the rig skipped.
  add_rig_tick(frame, tick);
  // Tells the host which command this tick applied (a late one is then seen as late).
  if (applied_ >= 0) add_applied_command(frame, static_cast<std::uint16_t>(applied_));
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
  for (const char* name : {"firmware.armed", "firmware.watchdog_trips", "firmware.commands", "firmware.sequence", "firmware.applied_command",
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
  values[at++] = static_cast<double>(applied_);   // the command frame applied at this tick, -1: none
  values[at++] = static_cast<double>(dropped_);
  values[at++] = static_cast<double>(corrupted_);
  values[at++] = static_cast<double>(duplicated_);
  values[at++] = holding_ ? 1.0 : 0.0;
  values[at++] = cut_now_ ? 1.0 : 0.0;
}

}  // namespace rigflow::hwio
