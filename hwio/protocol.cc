#include "hwio/protocol.h"

namespace rigflow::hwio {

std::uint16_t crc16(const std::uint8_t* data, std::size_t size) {
  std::uint16_t crc = 0xFFFF;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= static_cast<std::uint16_t>(data[i]) << 8;
    for (int bit = 0; bit < 8; ++bit)
      crc = (crc & 0x8000) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021) : static_cast<std::uint16_t>(crc << 1);
  }
  return crc;
}

std::size_t encode(const Frame& frame, std::uint8_t* buffer) {
  const int count = frame.count > kMaxChannels ? kMaxChannels : frame.count;
  buffer[0] = kSync0;
  buffer[1] = kSync1;
  buffer[2] = kProtocolVersion;
  buffer[3] = static_cast<std::uint8_t>(frame.type);
  buffer[4] = static_cast<std::uint8_t>(frame.sequence & 0xFF);
  buffer[5] = static_cast<std::uint8_t>(frame.sequence >> 8);
  buffer[6] = frame.flags;
  buffer[7] = static_cast<std::uint8_t>(count);
  std::size_t at = kHeaderBytes;
  for (int i = 0; i < count; ++i) {
    const auto value = static_cast<std::uint32_t>(frame.values[i]);
    for (int byte = 0; byte < 4; ++byte) buffer[at++] = static_cast<std::uint8_t>(value >> (8 * byte));
  }
  const std::uint16_t crc = crc16(buffer + 2, at - 2);
  buffer[at++] = static_cast<std::uint8_t>(crc & 0xFF);
  buffer[at++] = static_cast<std::uint8_t>(crc >> 8);
  return at;
}

bool FrameParser::push(std::uint8_t byte) {
  // Hunt for the sync pattern.
  if (size_ == 0 && byte != kSync0) {
    ++bytes_discarded_;
    return false;
  }
  if (size_ == 1 && byte != kSync1) {
    bytes_discarded_ += 1;
    size_ = byte == kSync0 ? 1 : 0;
    if (size_ == 0) ++bytes_discarded_;
    return false;
  }
  buffer_[size_++] = byte;
  if (size_ == 3 && byte != kProtocolVersion) {
    ++version_errors_;
    bytes_discarded_ += static_cast<long>(size_);
    size_ = 0;
    return false;
  }
  if (size_ == kHeaderBytes && buffer_[7] > kMaxChannels) {
    bytes_discarded_ += static_cast<long>(size_);
    size_ = 0;
    return false;
  }
  if (size_ < kHeaderBytes) return false;
  const std::size_t total = kHeaderBytes + 4 * static_cast<std::size_t>(buffer_[7]) + 2;
  if (size_ < total) return false;
  const bool valid = decode();
  size_ = 0;
  return valid;
}

bool FrameParser::decode() {
  const std::size_t body = size_ - 2;
  const std::uint16_t expected = static_cast<std::uint16_t>(buffer_[body] | (buffer_[body + 1] << 8));
  if (crc16(buffer_ + 2, body - 2) != expected) {
    ++crc_errors_;
    bytes_discarded_ += static_cast<long>(size_);
    return false;
  }
  frame_.type = static_cast<FrameType>(buffer_[3]);
  frame_.sequence = static_cast<std::uint16_t>(buffer_[4] | (buffer_[5] << 8));
  frame_.flags = buffer_[6];
  frame_.count = buffer_[7];
  for (int i = 0; i < frame_.count; ++i) {
    std::uint32_t value = 0;
    for (int byte = 0; byte < 4; ++byte)
      value |= static_cast<std::uint32_t>(buffer_[kHeaderBytes + 4 * i + byte]) << (8 * byte);
    frame_.values[i] = static_cast<std::int32_t>(value);
  }
  return true;
}

bool SequenceTracker::accept(std::uint16_t sequence) {
  if (!started_) {
    started_ = true;
    last_ = sequence;
    return true;
  }
  // Modular distance: 1..32767 ahead is new (the gap minus one frames were lost), else old.
  const auto ahead = static_cast<std::uint16_t>(sequence - last_);
  if (ahead == 0 || ahead >= 0x8000) {
    ++duplicates_;
    return false;
  }
  lost_ += ahead - 1;
  last_ = sequence;
  return true;
}

}  // namespace rigflow::hwio
