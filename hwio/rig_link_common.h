// What the host and the firmware ends of a rig link share (rig_link_host.cc,
// rig_link_firmware.cc): raw <-> engineering value conversion and frame sizes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hwio/rig_file.h"

namespace rigflow::hwio::link {

constexpr std::size_t kReceiveBytes = 2048;  // read from the transport at once

inline double to_value(const RigChannelSpec& channel, std::int32_t raw) { return raw * channel.scale + channel.offset; }
inline std::int32_t to_raw(const RigChannelSpec& channel, double value) {
  const double raw = std::round((value - channel.offset) / channel.scale);
  return static_cast<std::int32_t>(std::clamp(raw, -2147483648.0, 2147483647.0));
}

// Values in a frame: one past the highest channel number.
inline std::uint8_t channel_count(const std::vector<RigChannelSpec>& channels) {
  int count = 0;
  for (const auto& channel : channels) count = std::max(count, channel.channel + 1);
  return static_cast<std::uint8_t>(count);
}

}  // namespace rigflow::hwio::link
