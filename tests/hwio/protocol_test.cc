// The wire protocol: the CRC against the published check value, frames round-trip, corrupt
// and truncated frames are rejected and the parser resynchronises, sequence gaps are counted.
#include "hwio/protocol.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace rigflow::hwio {
namespace {

TEST(Protocol, CrcMatchesThePublishedCheckValue) {
  // CRC-16/CCITT-FALSE of the ASCII string "123456789" is 0x29B1 (the catalogue check value).
  const char* text = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const std::uint8_t*>(text), 9), 0x29B1);
}

Frame sample_frame() {
  Frame frame;
  frame.type = FrameType::kSensors;
  frame.sequence = 0xBEEF;
  frame.flags = flags::kArmed;
  frame.count = 3;
  frame.values[0] = 123456;
  frame.values[1] = -42;
  frame.values[2] = INT32_MIN;
  return frame;
}

TEST(Protocol, EncodesTheDocumentedLayout) {
  std::uint8_t buffer[kMaxFrameBytes];
  const std::size_t size = encode(sample_frame(), buffer);
  ASSERT_EQ(size, kHeaderBytes + 12 + 2);
  EXPECT_EQ(buffer[0], 0xA5);
  EXPECT_EQ(buffer[1], 0x5A);
  EXPECT_EQ(buffer[2], 1);
  EXPECT_EQ(buffer[3], 2);
  EXPECT_EQ(buffer[4], 0xEF);  // little-endian sequence
  EXPECT_EQ(buffer[5], 0xBE);
  EXPECT_EQ(buffer[7], 3);
  // -42 as int32 little-endian: D6 FF FF FF
  EXPECT_EQ(buffer[12], 0xD6);
  EXPECT_EQ(buffer[15], 0xFF);
}

TEST(Protocol, RoundTripsThroughTheParserAmidGarbage) {
  std::uint8_t buffer[kMaxFrameBytes];
  const std::size_t size = encode(sample_frame(), buffer);
  std::vector<std::uint8_t> stream = {0x00, 0xA5, 0x13, 0xA5};  // garbage, including false syncs
  stream.insert(stream.end(), buffer, buffer + size);
  FrameParser parser;
  int frames = 0;
  for (std::uint8_t byte : stream) frames += parser.push(byte);
  ASSERT_EQ(frames, 1);
  const Frame& frame = parser.frame();
  EXPECT_EQ(frame.type, FrameType::kSensors);
  EXPECT_EQ(frame.sequence, 0xBEEF);
  EXPECT_EQ(frame.flags, flags::kArmed);
  ASSERT_EQ(frame.count, 3);
  EXPECT_EQ(frame.values[0], 123456);
  EXPECT_EQ(frame.values[1], -42);
  EXPECT_EQ(frame.values[2], INT32_MIN);
}

TEST(Protocol, EverySingleBitFlipIsRejected) {
  std::uint8_t clean[kMaxFrameBytes];
  const std::size_t size = encode(sample_frame(), clean);
  for (std::size_t byte = 2; byte < size; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::uint8_t corrupt[kMaxFrameBytes];
      std::memcpy(corrupt, clean, size);
      corrupt[byte] ^= static_cast<std::uint8_t>(1 << bit);
      FrameParser parser;
      bool accepted = false;
      for (std::size_t i = 0; i < size; ++i) accepted = parser.push(corrupt[i]) || accepted;
      EXPECT_FALSE(accepted) << "byte " << byte << " bit " << bit;
      // A clean frame right after is still received (unless the flip lengthened the frame).
      if (byte != 7) {
        bool recovered = false;
        for (std::size_t i = 0; i < size; ++i) recovered = parser.push(clean[i]) || recovered;
        EXPECT_TRUE(recovered) << "byte " << byte << " bit " << bit;
      }
    }
  }
}

TEST(Protocol, SequenceTrackerCountsLossesAndDuplicatesAcrossWrapAround) {
  SequenceTracker tracker;
  EXPECT_TRUE(tracker.accept(65533));
  EXPECT_TRUE(tracker.accept(65534));
  EXPECT_FALSE(tracker.accept(65534));  // duplicate
  EXPECT_TRUE(tracker.accept(1));       // 65535 and 0 lost
  EXPECT_FALSE(tracker.accept(65535));  // late: older than the newest
  EXPECT_EQ(tracker.lost(), 2);
  EXPECT_EQ(tracker.duplicates(), 2);
}

}  // namespace
}  // namespace rigflow::hwio
