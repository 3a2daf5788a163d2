// Heartbeats and the firmware watchdog (docs/rig-protocol.md), on the link ends themselves
// over an in-memory datagram pipe, so the test decides exactly what the host sends when:
// - a firmware without a host sends heartbeats only, at the heartbeat interval;
// - a host's heartbeat makes it stream sensor frames but never arms it;
// - when commands stop (heartbeats going on), the actuators go safe once the watchdog time
//   has passed: at the first firmware tick after it, not before;
// - the host sends heartbeats while it waits for its loop, and stops when told.
#include <gtest/gtest.h>

#include <chrono>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "hwio/rig_link.h"
#include "tests/hwio/pipe_transport.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace {

using rigflow::testing::compile_file;
using rigflow::testing::source_path;

// Every frame waiting at one end, decoded.
std::vector<Frame> drain(Transport& end) {
  std::vector<Frame> frames;
  FrameParser parser;
  std::uint8_t buffer[512];
  long got;
  while ((got = end.receive(buffer, sizeof(buffer))) > 0)
    for (long i = 0; i < got; ++i)
      if (parser.push(buffer[i])) frames.push_back(parser.frame());
  return frames;
}

void send(Transport& end, FrameType type, std::uint16_t sequence, std::uint8_t frame_flags, std::int32_t value) {
  Frame frame;
  frame.type = type;
  frame.sequence = sequence;
  frame.flags = frame_flags;
  frame.count = type == FrameType::kCommand ? 1 : 0;
  frame.values[0] = value;
  std::uint8_t bytes[kMaxFrameBytes];
  end.send(bytes, encode(frame, bytes));
}

const std::string kRig = pipe_rig_text("1 ms", "100 ms", "heartbeat: 20 ms\n");

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

class FirmwareSide : public ::testing::Test {
 protected:
  FirmwareSide()
      : rig_(load_rig_text(kRig, "rig.yaml")), plant_(compile_file(source_path("diagrams/rigs/tlip_plant.yaml"))),
        workspace_(plant_->make_workspace()), host_(pipe_, true), firmware_end_(pipe_, false),
        firmware_(rig_, *plant_, firmware_end_, FaultSpec{}) {
    firmware_.bind(workspace_);
    applied_ = input_source_offset(*plant_, rig_.actuators[0]);
  }
  // One firmware tick; returns the applied motor voltage.
  double tick() {
    firmware_.read_inputs(ticks_, 1e-3 * static_cast<double>(ticks_));
    firmware_.write_outputs(ticks_, 1e-3 * static_cast<double>(ticks_));
    ++ticks_;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return workspace_.signals[applied_];
  }

  RigSpec rig_;
  std::unique_ptr<CompiledDiagram> plant_;
  Workspace workspace_;
  Pipe pipe_;
  PipeEnd host_, firmware_end_;
  FirmwareLink firmware_;
  int applied_ = 0;
  std::int64_t ticks_ = 0;
};

TEST_F(FirmwareSide, WithoutAHostSendsOnlyHeartbeatsAtTheInterval) {
  const auto start = std::chrono::steady_clock::now();
  while (seconds_since(start) < 0.3) tick();
  const double elapsed = seconds_since(start);
  const std::vector<Frame> frames = drain(host_);
  long heartbeats = 0;
  for (const Frame& frame : frames) {
    EXPECT_EQ(frame.type, FrameType::kHeartbeat);
    EXPECT_EQ(frame.count, 0);
    EXPECT_EQ(frame.flags & flags::kArmed, 0);
    heartbeats += frame.type == FrameType::kHeartbeat;
  }
  // At most one per 20 ms (plus the first at once); a stalled test thread may make fewer.
  EXPECT_LE(heartbeats, static_cast<long>(elapsed / 0.020) + 1);
  EXPECT_GE(heartbeats, 3);
  EXPECT_EQ(heartbeats, firmware_.heartbeats_sent());
  EXPECT_FALSE(firmware_.host_present());
}

TEST_F(FirmwareSide, AHostHeartbeatStartsTheSensorStreamButNeverArms) {
  tick();
  drain(host_);
  std::uint16_t sequence = 0;
  for (int i = 0; i < 50; ++i) {
    if (i % 10 == 0) send(host_, FrameType::kHeartbeat, ++sequence, 0, 0);
    EXPECT_EQ(tick(), 0.0);  // the safe value, all along
  }
  long sensors = 0;
  for (const Frame& frame : drain(host_)) {
    sensors += frame.type == FrameType::kSensors;
    EXPECT_EQ(frame.flags & flags::kArmed, 0);
  }
  EXPECT_GE(sensors, 45);  // one per tick once the first heartbeat arrived
  EXPECT_EQ(firmware_.heartbeats_received(), 5);
  EXPECT_EQ(firmware_.commands_received(), 0);
  EXPECT_TRUE(firmware_.host_present());
}

TEST_F(FirmwareSide, WatchdogSetsTheActuatorsSafeOnceCommandsStopDespiteHeartbeats) {
  using clock = std::chrono::steady_clock;
  std::uint16_t sequence = 0;
  clock::time_point last_command_before, last_command_after;
  for (int i = 0; i < 60; ++i) {  // armed commands of 5 V
    send(host_, FrameType::kCommand, ++sequence, flags::kArmed, 50000);
    last_command_before = clock::now();
    const double applied = tick();
    last_command_after = clock::now();
    ASSERT_NEAR(applied, 5.0, 1e-12);
  }
  // Only heartbeats from now on. Record each tick's time bracket until the motor is off.
  int trip = -1;
  std::vector<clock::time_point> before, after;
  for (int i = 0; i < 1000 && trip < 0; ++i) {
    if (i % 20 == 0) send(host_, FrameType::kHeartbeat, ++sequence, 0, 0);
    before.push_back(clock::now());
    const double applied = tick();
    after.push_back(clock::now());
    if (applied == 0.0) trip = i;
  }
  ASSERT_GE(trip, 0) << "the watchdog never tripped";
  EXPECT_EQ(firmware_.watchdog_trips(), 1);
  // The firmware read the last command between last_command_before and _after; the watchdog
  // (100 ms) may trip only after that time has passed, and must at the first tick after it.
  const auto watchdog = std::chrono::milliseconds(100);
  EXPECT_GT(after[trip] - last_command_before, watchdog);
  if (trip > 0) {
    EXPECT_LE(before[trip - 1] - last_command_after, watchdog);
  }
  // The rig reports it: its frames after the trip are not armed and say "watchdog tripped".
  const std::vector<Frame> frames = drain(host_);
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.back().flags & flags::kArmed, 0);
  EXPECT_NE(frames.back().flags & flags::kWatchdogTripped, 0);
}

TEST(HostLinkHeartbeats, SentWhileWaitingForTheLoopAndStoppedOnRequest) {
  const RigSpec rig = load_rig_text(kRig, "rig.yaml");
  auto controller = compile_file(source_path("diagrams/tlip_momentum.yaml"));
  Pipe pipe;
  PipeEnd host_end(pipe, true), firmware_end(pipe, false);
  HostLink host(rig, *controller, host_end);
  const auto start = std::chrono::steady_clock::now();
  host.start_heartbeats();
  std::this_thread::sleep_for(std::chrono::milliseconds(110));
  host.stop_heartbeats();
  const double elapsed = seconds_since(start);
  const std::vector<Frame> frames = drain(firmware_end);
  ASSERT_GE(frames.size(), 2u);
  EXPECT_LE(static_cast<double>(frames.size()), elapsed / 0.020 + 1);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].type, FrameType::kHeartbeat);
    EXPECT_EQ(frames[i].sequence, i + 1);  // the host's one sequence, no gaps
  }
  EXPECT_EQ(static_cast<long>(frames.size()), host.heartbeats_sent());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(drain(firmware_end).empty()) << "heartbeats went on after stop";
}

}  // namespace
}  // namespace rigflow::hwio
