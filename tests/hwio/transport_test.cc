// Transports: serial through a pseudo-terminal pair, UDP on 127.0.0.1; frames cross intact.
#include "hwio/transport.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "hwio/protocol.h"

namespace rigflow::hwio {
namespace {

Frame command_frame(std::uint16_t sequence) {
  Frame frame;
  frame.type = FrameType::kCommand;
  frame.sequence = sequence;
  frame.count = 2;
  frame.values[0] = 1000 + sequence;
  frame.values[1] = -7;
  return frame;
}

// Polls `transport` until a frame arrives or a second passes.
bool receive_frame(Transport& transport, FrameParser& parser) {
  std::uint8_t buffer[256];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (std::chrono::steady_clock::now() < deadline) {
    const long got = transport.receive(buffer, sizeof(buffer));
    EXPECT_GE(got, 0);
    for (long i = 0; i < got; ++i)
      if (parser.push(buffer[i])) return true;
    if (got == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

TEST(UdpTransport, FramesCrossTheLoopback) {
  UdpTransport firmware(0, 1);  // bound first to learn its port
  UdpTransport host(0, firmware.local_port());
  UdpTransport firmware_side(0, host.local_port());
  std::uint8_t buffer[kMaxFrameBytes];
  for (std::uint16_t sequence = 1; sequence <= 20; ++sequence) {
    const std::size_t size = encode(command_frame(sequence), buffer);
    ASSERT_TRUE(host.send(buffer, size));
    FrameParser parser;
    ASSERT_TRUE(receive_frame(firmware, parser));
    EXPECT_EQ(parser.frame().sequence, sequence);
    EXPECT_EQ(parser.frame().values[0], 1000 + sequence);
  }
  EXPECT_NE(host.describe().find("127.0.0.1"), std::string::npos);
  std::uint8_t nothing[16];
  EXPECT_EQ(firmware_side.receive(nothing, sizeof(nothing)), 0);  // non-blocking when empty
}

TEST(UdpTransport, RejectsANonNumericAddress) {
  EXPECT_THROW(UdpTransport(0, 9, "not-an-address"), std::invalid_argument);
}

TEST(SerialTransport, FramesCrossAPseudoTerminalPair) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string device = ptsname(master);
  termios raw{};
  tcgetattr(master, &raw);
  cfmakeraw(&raw);
  tcsetattr(master, TCSANOW, &raw);
  fcntl(master, F_SETFL, O_NONBLOCK);

  SerialTransport host(device, 115200);
  std::uint8_t buffer[kMaxFrameBytes];
  // Host -> firmware side (the master end), byte stream reassembled by the parser.
  for (std::uint16_t sequence = 1; sequence <= 10; ++sequence) {
    const std::size_t size = encode(command_frame(sequence), buffer);
    ASSERT_TRUE(host.send(buffer, size));
  }
  FrameParser parser;
  int frames = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (frames < 10 && std::chrono::steady_clock::now() < deadline) {
    std::uint8_t chunk[64];
    const ssize_t got = ::read(master, chunk, sizeof(chunk));
    for (ssize_t i = 0; i < got; ++i) {
      if (!parser.push(chunk[i])) continue;
      ++frames;
      EXPECT_EQ(parser.frame().sequence, frames);
      EXPECT_EQ(parser.frame().values[0], 1000 + frames);
    }
    if (got <= 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  EXPECT_EQ(frames, 10);
  // Firmware side -> host, including bytes that a cooked terminal would have translated.
  Frame reply = command_frame(77);
  reply.values[1] = 0x0D0A0304;  // CR, LF, ^C, ^D
  const std::size_t size = encode(reply, buffer);
  ASSERT_EQ(::write(master, buffer, size), static_cast<ssize_t>(size));
  FrameParser host_parser;
  ASSERT_TRUE(receive_frame(host, host_parser));
  EXPECT_EQ(host_parser.frame().values[1], 0x0D0A0304);
  ::close(master);
}

TEST(SerialTransport, ReportsAMissingDeviceByName) {
  try {
    SerialTransport transport("/dev/does-not-exist-rigflow", 115200);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/does-not-exist-rigflow"), std::string::npos);
  }
  EXPECT_THROW(termios_speed(12345), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::hwio
