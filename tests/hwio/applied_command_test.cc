// The sensors frames' optional applied-command field (docs/rig-protocol.md, "The applied
// command"): its encoding, the emulated firmware naming the command frame it applied at each
// tick, and the host logging it as rig.applied beside the command it sent (rig.command_sequence)
// or -1 for a rig that does not send it, whose channels it still reads.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "framework/diagram.h"
#include "framework/loader.h"
#include "hwio/in_memory_rig.h"
#include "hwio/register.h"
#include "hwio/rig_link.h"
#include "tests/hwio/pipe_transport.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace applied_command_test {

using rigflow::testing::compile_file;
using rigflow::testing::source_path;

TEST(AppliedCommand, IsTheLastValueOfASensorsFrameMarkedByFlagBit3) {
  Frame frame;
  frame.type = FrameType::kSensors;
  frame.sequence = 9;
  frame.flags = flags::kArmed;
  frame.count = 2;
  frame.values[0] = -5;
  frame.values[1] = 70000;
  ASSERT_TRUE(add_applied_command(frame, 0xBEEF));
  std::uint8_t bytes[kMaxFrameBytes];
  const std::size_t size = encode(frame, bytes);
  ASSERT_EQ(size, kHeaderBytes + 3 * 4 + 2);
  EXPECT_EQ(bytes[6], 0x09);  // armed | applied command
  EXPECT_EQ(bytes[7], 3);     // two channels and the field
  const std::uint8_t field[4] = {0xEF, 0xBE, 0x00, 0x00};
  EXPECT_TRUE(std::equal(field, field + 4, bytes + kHeaderBytes + 8));
  FrameParser parser;
  bool got = false;
  for (std::size_t i = 0; i < size; ++i) got = parser.push(bytes[i]);
  ASSERT_TRUE(got);
  EXPECT_EQ(channel_values(parser.frame()), 2);
  EXPECT_EQ(applied_command(parser.frame()), 0xBEEF);
  EXPECT_EQ(parser.frame().values[1], 70000);
}

TEST(AppliedCommand, AFrameWithoutTheFlagSaysNothingAndAFullFrameHasNoRoom) {
  Frame frame;
  frame.type = FrameType::kSensors;
  frame.count = 4;
  EXPECT_EQ(channel_values(frame), 4);
  EXPECT_EQ(applied_command(frame), -1);
  frame.count = kMaxChannels;
  EXPECT_FALSE(add_applied_command(frame, 3));
  EXPECT_EQ(frame.count, kMaxChannels);
  EXPECT_EQ(frame.flags & flags::kAppliedCommand, 0);
}

const std::string kRig = pipe_rig_text("1 ms", "100 ms");

void send_command(Transport& end, std::uint16_t sequence, std::int32_t value) {
  Frame frame;
  frame.type = FrameType::kCommand;
  frame.sequence = sequence;
  frame.flags = flags::kArmed;
  frame.count = 1;
  frame.values[0] = value;
  std::uint8_t bytes[kMaxFrameBytes];
  end.send(bytes, encode(frame, bytes));
}

// The sensors frames waiting at the host's end, decoded.
std::vector<Frame> sensor_frames(Transport& end) {
  std::vector<Frame> frames;
  FrameParser parser;
  std::uint8_t buffer[512];
  long got;
  while ((got = end.receive(buffer, sizeof(buffer))) > 0)
    for (long i = 0; i < got; ++i)
      if (parser.push(buffer[i]) && parser.frame().type == FrameType::kSensors) frames.push_back(parser.frame());
  return frames;
}

TEST(AppliedCommand, TheFirmwareNamesTheCommandItAppliedAtEachTick) {
  const RigSpec rig = load_rig_text(kRig, "rig.yaml");
  auto plant = compile_file(source_path("diagrams/rigs/tlip_plant.yaml"));
  Workspace workspace = plant->make_workspace();
  Pipe pipe;
  PipeEnd host(pipe, true), firmware_end(pipe, false);
  FirmwareLink firmware(rig, *plant, firmware_end, FaultSpec{});
  firmware.bind(workspace);
  auto tick = [&, t = 0]() mutable {
    firmware.read_inputs(t, 1e-3 * t);
    firmware.write_outputs(t, 1e-3 * t);
    ++t;
  };
  // Commands 7, then 8 and 9 before one tick (the rig applies the latest), then none.
  const std::uint16_t sent_before_tick[][2] = {{7, 7}, {8, 9}, {0, 0}};
  const long named[] = {7, 9, 9};
  for (int k = 0; k < 3; ++k) {
    for (std::uint16_t s = sent_before_tick[k][0]; s != 0 && s <= sent_before_tick[k][1]; ++s)
      send_command(host, s, 10000 * s);
    tick();
    const std::vector<Frame> frames = sensor_frames(host);
    ASSERT_EQ(frames.size(), 1u) << "tick " << k;
    EXPECT_EQ(channel_values(frames[0]), 1);
    EXPECT_EQ(applied_command(frames[0]), named[k]) << "tick " << k;
  }
  // The emulator's own log says the same.
  const std::vector<std::string> names = firmware.log_columns();
  std::vector<double> values(names.size());
  firmware.fill_log_columns(values.data());
  const auto at = std::find(names.begin(), names.end(), "firmware.applied_command");
  ASSERT_NE(at, names.end());
  EXPECT_EQ(values[at - names.begin()], 9.0);
}

// One tick of the host against the in-memory rig: read, command, the log row.
struct HostRow {
  double applied, command_sequence, theta1;
};

std::vector<HostRow> host_rows(bool rig_says_applied) {
  const RigSpec rig = load_rig_file(source_path("diagrams/rigs/tlip_udp.yaml"));
  Diagram diagram = build_diagram(load_diagram_file(source_path("diagrams/tlip_momentum.yaml")), standard_and_hwio_registry());
  CompileOptions compile;
  for (const std::string& name : rig.replaces) compile.replaced_blocks.push_back(diagram.block_index(name));
  const CompiledDiagram compiled(std::move(diagram), compile);
  Workspace workspace = compiled.make_workspace();
  InMemoryRig transport(rig, rig_says_applied);
  HostLink link(rig, compiled, transport);
  link.bind(workspace);
  EXPECT_TRUE(link.wait_for_rig(1.0));  // safe commands 1 and 2: the rig's answer to 2 is kept
  const std::vector<std::string> names = link.log_columns();
  const auto column = [&](const std::string& name) {
    return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const int applied = column("rig.applied"), sent = column("rig.command_sequence"), theta1 = column("rig.sensor.plant.x[0]");
  EXPECT_LT(theta1, static_cast<int>(names.size()));
  std::vector<HostRow> rows;
  std::vector<double> values(names.size());
  for (int tick = 0; tick < 3; ++tick) {
    EXPECT_TRUE(link.read_inputs(tick, 1e-3 * tick)) << link.failure_message();
    EXPECT_TRUE(link.write_outputs(tick, 1e-3 * tick)) << link.failure_message();
    link.fill_log_columns(values.data());
    rows.push_back({values[applied], values[sent], values[theta1]});
  }
  return rows;
}

TEST(AppliedCommand, TheHostLogsItBesideTheCommandItSentAndMinusOneForARigThatDoesNotSay) {
  const std::vector<HostRow> says = host_rows(true), silent = host_rows(false);
  // Row k read the answer to the command sent at row k - 1 (before the loop: command 2).
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(says[k].command_sequence, 3 + k) << "row " << k;
    EXPECT_EQ(says[k].applied, 2 + k) << "row " << k;
    EXPECT_EQ(silent[k].command_sequence, 3 + k) << "row " << k;
    EXPECT_EQ(silent[k].applied, -1) << "row " << k;
    EXPECT_EQ(says[k].theta1, silent[k].theta1) << "row " << k;  // the channels read alike
  }
}

}  // namespace applied_command_test
}  // namespace rigflow::hwio
