// The rig wire protocol, version 1 (docs/rig-protocol.md). One frame:
//
//   offset  size  field
//   0       2     sync 0xA5 0x5A
//   2       1     protocol version (1)
//   3       1     frame type (Command, Sensors, Heartbeat)
//   4       2     sequence number, uint16 little-endian, +1 per frame sent by each side
//   6       1     flags (bit 0 armed, bit 1 watchdog tripped, bit 2 emergency stop,
//                 bit 3 a sensors frame's last value is the applied command's sequence number,
//                 bit 4 a sensors frame carries the rig's tick: the value before that
//                 sequence number, or the last value without bit 3)
//   7       1     channel count n (0..kMaxChannels)
//   8       4n    channel values, int32 little-endian (raw counts / PWM ticks)
//   8+4n    2     CRC-16/CCITT-FALSE of bytes 2 .. 8+4n-1, little-endian
//
// Integers only, fixed layout, no allocation: a microcontroller implements it in a page of C.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rigflow::hwio {

constexpr std::uint8_t kProtocolVersion = 1;
constexpr std::uint8_t kSync0 = 0xA5, kSync1 = 0x5A;
constexpr int kMaxChannels = 32;
constexpr std::size_t kHeaderBytes = 8;
constexpr std::size_t kMaxFrameBytes = kHeaderBytes + 4 * kMaxChannels + 2;

enum class FrameType : std::uint8_t { kCommand = 1, kSensors = 2, kHeartbeat = 3 };

namespace flags {
constexpr std::uint8_t kArmed = 1 << 0;
constexpr std::uint8_t kWatchdogTripped = 1 << 1;
constexpr std::uint8_t kEmergencyStop = 1 << 2;
// Sensors frames only, optional: the frame's last value is not a channel but the sequence number
// of the command frame whose values the rig applied at the tick this frame reports.
constexpr std::uint8_t kAppliedCommand = 1 << 3;
// Sensors frames only, optional: one value (before the applied command's, if any) is the rig's
// tick at which the frame was made, counting every period since the rig started, the ones a late
// tick skipped included (a uint32 in the int32's bits, wrapping).
constexpr std::uint8_t kRigTick = 1 << 4;
}  // namespace flags

struct Frame {
  FrameType type = FrameType::kHeartbeat;
  std::uint16_t sequence = 0;
  std::uint8_t flags = 0;
  std::uint8_t count = 0;
  std::int32_t values[kMaxChannels] = {};
};

// How many of a sensors frame's values are channels: all but the applied command's sequence
// number and the rig's tick, where the frame carries them.
inline int channel_values(const Frame& frame) {
  const int extra = ((frame.flags & flags::kAppliedCommand) ? 1 : 0) + ((frame.flags & flags::kRigTick) ? 1 : 0);
  return frame.count > extra ? frame.count - extra : 0;
}

// The sequence number of the command frame the rig applied at this frame's tick, or -1 where the
// frame does not say (a rig that does not send it, or before its first command).
inline long applied_command(const Frame& frame) {
  if (!(frame.flags & flags::kAppliedCommand) || frame.count == 0) return -1;
  return static_cast<long>(static_cast<std::uint16_t>(frame.values[frame.count - 1]));
}

// The rig's tick at which this frame was made (0 .. 2^32 - 1), or -1 where the frame does not say.
inline long long rig_tick(const Frame& frame) {
  const int at = frame.count - 1 - ((frame.flags & flags::kAppliedCommand) ? 1 : 0);
  if (!(frame.flags & flags::kRigTick) || at < 0) return -1;
  return static_cast<long long>(static_cast<std::uint32_t>(frame.values[at]));
}

// Appends the rig's tick (modulo 2^32) to a sensors frame whose channel values are filled in,
// before the applied command (call it first); false (the frame unchanged) when the frame has no
// room left or already carries the applied command.
inline bool add_rig_tick(Frame& frame, std::int64_t tick) {
  if (frame.count >= kMaxChannels || (frame.flags & flags::kAppliedCommand)) return false;
  frame.values[frame.count++] = static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(tick)));
  frame.flags = static_cast<std::uint8_t>(frame.flags | flags::kRigTick);
  return true;
}

// Appends the applied command's sequence number to a sensors frame whose channel values are
// filled in; false (the frame unchanged) when the frame has no room left for it.
inline bool add_applied_command(Frame& frame, std::uint16_t sequence) {
  if (frame.count >= kMaxChannels) return false;
  frame.values[frame.count++] = sequence;
  frame.flags = static_cast<std::uint8_t>(frame.flags | flags::kAppliedCommand);
  return true;
}

// CRC-16/CCITT-FALSE: polynomial 0x1021, initial value 0xFFFF, no reflection, no final XOR.
std::uint16_t crc16(const std::uint8_t* data, std::size_t size);

// Writes `frame` into `buffer` (at least kMaxFrameBytes); returns the number of bytes.
std::size_t encode(const Frame& frame, std::uint8_t* buffer);

// Reassembles frames from a byte stream (serial) or from datagrams (UDP: feed each whole).
// Garbage before a sync pattern is skipped; a bad CRC, version or count drops the candidate
// frame and resynchronises on the next sync pattern. Allocates nothing.
class FrameParser {
 public:
  // Consumes one byte; true when a complete valid frame is now in frame().
  bool push(std::uint8_t byte);
  const Frame& frame() const { return frame_; }

  long crc_errors() const { return crc_errors_; }
  long version_errors() const { return version_errors_; }
  long bytes_discarded() const { return bytes_discarded_; }

 private:
  bool decode();
  std::uint8_t buffer_[kMaxFrameBytes] = {};
  std::size_t size_ = 0;
  Frame frame_;
  long crc_errors_ = 0, version_errors_ = 0, bytes_discarded_ = 0;
};

// Tracks a peer's sequence numbers: frames lost in between, and duplicated or old frames.
class SequenceTracker {
 public:
  // Returns true if the frame is new (to be used), false for a duplicate or an older one.
  bool accept(std::uint16_t sequence);
  long lost() const { return lost_; }
  long duplicates() const { return duplicates_; }
  std::uint16_t last() const { return last_; }  // the last sequence number accepted

 private:
  bool started_ = false;
  std::uint16_t last_ = 0;
  long lost_ = 0, duplicates_ = 0;
};

}  // namespace rigflow::hwio
