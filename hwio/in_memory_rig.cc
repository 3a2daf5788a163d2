#include "hwio/in_memory_rig.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rigflow::hwio {

bool InMemoryRig::send(const std::uint8_t* data, std::size_t size) {
  Frame frame;
  frame.type = FrameType::kSensors;
  frame.sequence = ++sequence_;
  frame.flags = flags::kArmed;
  frame.count = 0;
  // Near the pendulum's trim (theta1 0.1356 rad, theta2 -20 deg); the values do not change the
  // controller's cost.
  const double wobble = 1e-3 * static_cast<double>(sequence_ % 200) - 0.1;
  const double state[4] = {0.1356 + wobble, wobble, -0.349 - wobble, -wobble};
  for (const auto& channel : rig_.sensors) {
    frame.values[channel.channel] =
        static_cast<std::int32_t>(std::lround((state[channel.channel % 4] - channel.offset) / channel.scale));
    frame.count = static_cast<std::uint8_t>(std::max<int>(frame.count, channel.channel + 1));
  }
  // The command's sequence number, bytes 4-5 little-endian (docs/rig-protocol.md).
  if (says_applied_ && size >= kHeaderBytes && data[3] == static_cast<std::uint8_t>(FrameType::kCommand))
    add_applied_command(frame, static_cast<std::uint16_t>(data[4] | (data[5] << 8)));
  size_ = encode(frame, bytes_);
  ++answered_;
  return true;
}

long InMemoryRig::receive(std::uint8_t* buffer, std::size_t capacity) {
  if (size_ == 0 || size_ > capacity) return 0;
  std::memcpy(buffer, bytes_, size_);
  const long got = static_cast<long>(size_);
  size_ = 0;
  return got;
}

}  // namespace rigflow::hwio
