// The sensors frames' optional rig tick (docs/rig-protocol.md, "The rig's tick"): its encoding
// beside the applied command, the emulated firmware under the real-time executor numbering its
// frames by its ticks (a late tick that covered k periods advances the tick by k and the sequence
// number by one), and the host logging it as rig.tick, or -1 for a rig that does not send it,
// whose frames it decodes as before.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "framework/diagram.h"
#include "framework/loader.h"
#include "framework/realtime/realtime_executor.h"
#include "hwio/in_memory_rig.h"
#include "hwio/register.h"
#include "hwio/rig_link.h"
#include "tests/hwio/pipe_transport.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace rig_tick_test {

using rigflow::testing::compile_file;
using rigflow::testing::source_path;

Frame sensors_frame(int channels) {
  Frame frame;
  frame.type = FrameType::kSensors;
  frame.sequence = 4;
  frame.flags = flags::kArmed;
  frame.count = static_cast<std::uint8_t>(channels);
  for (int c = 0; c < channels; ++c) frame.values[c] = 100 + c;
  return frame;
}

Frame decoded(const Frame& frame) {
  std::uint8_t bytes[kMaxFrameBytes];
  const std::size_t size = encode(frame, bytes);
  FrameParser parser;
  bool got = false;
  for (std::size_t i = 0; i < size; ++i) got = parser.push(bytes[i]);
  EXPECT_TRUE(got);
  return parser.frame();
}

TEST(RigTick, IsTheValueBeforeTheAppliedCommandMarkedByFlagBit4AndWrapsAt2To32) {
  Frame frame = sensors_frame(2);
  ASSERT_TRUE(add_rig_tick(frame, (1LL << 32) + 7));  // the tick modulo 2^32
  ASSERT_TRUE(add_applied_command(frame, 0xBEEF));
  std::uint8_t bytes[kMaxFrameBytes];
  ASSERT_EQ(encode(frame, bytes), kHeaderBytes + 4 * 4 + 2);
  EXPECT_EQ(bytes[6], flags::kArmed | flags::kAppliedCommand | flags::kRigTick);  // 0x19
  EXPECT_EQ(bytes[7], 4);
  const std::uint8_t tick[4] = {7, 0, 0, 0};
  EXPECT_TRUE(std::equal(tick, tick + 4, bytes + kHeaderBytes + 8));
  const Frame got = decoded(frame);
  EXPECT_EQ(channel_values(got), 2);
  EXPECT_EQ(rig_tick(got), 7);
  EXPECT_EQ(applied_command(got), 0xBEEF);  // still the last value: a host that knows only bit 3 reads it

  Frame high = sensors_frame(1);  // a tick above 2^31 - 1 is not negative
  ASSERT_TRUE(add_rig_tick(high, 4000000000LL));
  EXPECT_EQ(rig_tick(decoded(high)), 4000000000LL);
  EXPECT_EQ(applied_command(decoded(high)), -1);
  EXPECT_EQ(channel_values(decoded(high)), 1);
}

TEST(RigTick, AFrameWithoutTheFlagHasNoTickAndTheTickComesBeforeTheAppliedCommand) {
  Frame old = sensors_frame(3);
  ASSERT_TRUE(add_applied_command(old, 12));  // a rig of before the field
  const Frame got = decoded(old);
  EXPECT_EQ(rig_tick(got), -1);
  EXPECT_EQ(channel_values(got), 3);
  EXPECT_EQ(applied_command(got), 12);
  EXPECT_FALSE(add_rig_tick(old, 5));  // after the applied command: refused, the frame unchanged
  EXPECT_EQ(old.count, 4);
  Frame full = sensors_frame(kMaxChannels);
  EXPECT_FALSE(add_rig_tick(full, 5));
  EXPECT_EQ(rig_tick(full), -1);
}

const std::string kRig = pipe_rig_text("2 ms", "1 s");

// The firmware, its read stalling 2.5 periods at the ticks given: the executor's next tick then
// comes three periods later (two skipped), as when the machine delays the emulator.
class StallingFirmware : public realtime::RealtimeIo {
 public:
  StallingFirmware(FirmwareLink& link, double period, std::vector<std::int64_t> stalls)
      : link_(link), period_(period), stalls_(std::move(stalls)) {}
  void bind(Workspace& workspace) override { link_.bind(workspace); }
  bool read_inputs(std::int64_t tick, double time) override {
    if (std::find(stalls_.begin(), stalls_.end(), tick) != stalls_.end()) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(2.5 * period_);
      while (std::chrono::steady_clock::now() < until) {
      }
    }
    return link_.read_inputs(tick, time);
  }
  bool write_outputs(std::int64_t tick, double time) override { return link_.write_outputs(tick, time); }
  void write_safe_outputs() override { link_.write_safe_outputs(); }

 private:
  FirmwareLink& link_;
  double period_;
  std::vector<std::int64_t> stalls_;
};

TEST(RigTick, TheEmulatorsTickAdvancesByThePeriodsALateTickCoveredAndItsSequenceByOne) {
  const RigSpec rig = load_rig_text(kRig, "rig.yaml");
  auto plant = compile_file(source_path("diagrams/rigs/tlip_plant.yaml"));
  Pipe pipe;
  PipeEnd host(pipe, true), firmware_end(pipe, false);
  FirmwareLink firmware(rig, *plant, firmware_end, FaultSpec{});
  StallingFirmware io(firmware, rig.period, {20, 40});
  {  // the host is there: a heartbeat before the loop starts
    Frame hello;
    hello.sequence = 1;
    std::uint8_t bytes[kMaxFrameBytes];
    host.send(bytes, encode(hello, bytes));
  }
  realtime::RealtimeOptions options;
  options.period = rig.period;
  options.duration = 0.12;
  options.realtime_priority = false;
  options.max_consecutive_overruns = 1 << 30;
  options.warn = [](const std::string&) {};
  realtime::RealtimeExecutor executor(*plant, options, &io);
  executor.start();
  executor.wait();
  std::vector<Frame> frames;
  FrameParser parser;
  std::uint8_t buffer[512];
  long got;
  while ((got = host.receive(buffer, sizeof(buffer))) > 0)
    for (long i = 0; i < got; ++i)
      if (parser.push(buffer[i]) && parser.frame().type == FrameType::kSensors) frames.push_back(parser.frame());
  ASSERT_GE(frames.size(), 30u);
  EXPECT_EQ(rig_tick(frames.front()), 0);
  long long skipped = 0;
  bool covered_the_stall = false;
  for (std::size_t f = 1; f < frames.size(); ++f) {
    EXPECT_EQ(static_cast<std::uint16_t>(frames[f].sequence - frames[f - 1].sequence), 1) << "frame " << f;
    const long long step = rig_tick(frames[f]) - rig_tick(frames[f - 1]);
    EXPECT_GE(step, 1) << "frame " << f;
    if (rig_tick(frames[f - 1]) == 20 || rig_tick(frames[f - 1]) == 40) {
      EXPECT_GE(step, 3) << "after the stall at tick " << rig_tick(frames[f - 1]);  // 2.5 periods: two skipped
      covered_the_stall = true;
    }
    skipped += step - 1;
  }
  EXPECT_TRUE(covered_the_stall);
  // Every period the executor skipped shows in the ticks, and only those.
  EXPECT_EQ(skipped, executor.statistics().skipped_periods);
  EXPECT_EQ(static_cast<long long>(frames.size()), executor.statistics().ticks);
}

// The host's log column rig.tick: the tick of the last frame read, -1 for the in-memory rig,
// which does not send it (a rig of before the field), whose channel the host reads all the same.
TEST(RigTick, TheHostLogsItAndMinusOneForARigThatDoesNotSendIt) {
  const RigSpec rig = load_rig_text(kRig, "rig.yaml");
  auto plant = compile_file(source_path("diagrams/rigs/tlip_plant.yaml"));
  Diagram diagram = build_diagram(load_diagram_file(source_path("diagrams/tlip_momentum.yaml")), standard_and_hwio_registry());
  CompileOptions compile;
  for (const std::string& name : rig.replaces) compile.replaced_blocks.push_back(diagram.block_index(name));
  const CompiledDiagram compiled(std::move(diagram), compile);
  Workspace host_workspace = compiled.make_workspace(), plant_workspace = plant->make_workspace();

  Pipe pipe;
  PipeEnd host_end(pipe, true), firmware_end(pipe, false);
  FirmwareLink firmware(rig, *plant, firmware_end, FaultSpec{});
  firmware.bind(plant_workspace);
  HostLink link(rig, compiled, host_end);
  link.bind(host_workspace);
  InMemoryRig old_rig(rig);
  HostLink old_link(rig, compiled, old_rig);
  old_link.bind(host_workspace);
  const std::vector<std::string> names = link.log_columns();
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const std::size_t tick = column("rig.tick"), theta1 = column("rig.sensor.plant.x[0]");
  ASSERT_LT(tick, names.size());
  std::vector<double> values(names.size());
  firmware.read_inputs(0, 0);  // nothing from the host yet: a heartbeat
  firmware.write_outputs(0, 0);
  for (const std::int64_t rig_tick_now : {1, 2, 5}) {  // ticks 3 and 4 skipped
    link.write_safe_outputs();                          // a command: the host is there
    firmware.read_inputs(rig_tick_now, 2e-3 * rig_tick_now);
    firmware.write_outputs(rig_tick_now, 2e-3 * rig_tick_now);
    ASSERT_TRUE(link.read_inputs(rig_tick_now, 0)) << link.failure_message();
    link.fill_log_columns(values.data());
    EXPECT_EQ(values[tick], static_cast<double>(rig_tick_now));
  }
  ASSERT_TRUE(old_link.wait_for_rig(1.0));
  ASSERT_TRUE(old_link.read_inputs(0, 0)) << old_link.failure_message();
  ASSERT_TRUE(old_link.write_outputs(0, 0)) << old_link.failure_message();
  old_link.fill_log_columns(values.data());
  EXPECT_EQ(values[tick], -1.0);
  EXPECT_NEAR(values[theta1], 0.1356, 0.1001);  // the in-memory rig's pendulum near its trim, +- its wobble
}

}  // namespace rig_tick_test
}  // namespace rigflow::hwio
