// hwio/rig_file: the interlock keys (sensor `name` and `limits`, `arm_when`, `max_saturated`),
// read as docs/rig.md says, and the catalogue of their bad input: each error placed at
// FILE:LINE:COL. The expected place is found in the test's own text (the line of the edit, the
// column of the token the error is about), not taken from rigflow's output.
#include "hwio/rig_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "framework/loader.h"
#include "hwio/register.h"
#include "hwio/rig_binding.h"
#include "hwio/rig_link.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace rig_file_test {

// Lines 1..11; each case replaces one line.
const std::vector<std::string> kLines = {
    "rigflow_rig: 1",
    "transport: {type: udp, port: 47400}",
    "period: 1 ms",
    "replaces: [plant]",
    "sensors:",
    "  - {channel: 0, port: \"plant.x[0]\", name: theta1, limits: [-0.5, 0.5]}",
    "  - {channel: 1, port: \"plant.x[1]\", name: theta1_rate}",
    "actuators:",
    "  - {channel: 0, port: plant.V, scale: 1e-4, limits: [-12, 12], safe: 0}",
    "arm_when: {condition: \"abs(theta1) < 0.05 and abs(theta1_rate) < 0.2\", dwell: 20 ms, disarm_when_lost: true}",
    "max_saturated: 200 ms",
};

std::string text_with(int line, const std::string& replacement) {
  std::string text;
  for (int i = 0; i < static_cast<int>(kLines.size()); ++i) text += (i + 1 == line ? replacement : kLines[i]) + "\n";
  return text;
}

std::string error_of(const std::string& text) {
  try {
    load_rig_text(text, "interlocks.rig.yaml");
  } catch (const UserError& e) {
    return e.what();
  }
  return "(accepted)";
}

struct BadInput {
  int line;
  std::string replacement;
  std::string at;  // the token the error points at: its first occurrence on the line
  std::string message;
};

TEST(RigFileInterlocks, EveryKeyIsRead) {
  const RigSpec rig = load_rig_text(text_with(0, ""), "interlocks.rig.yaml");
  ASSERT_EQ(rig.sensors.size(), 2u);
  EXPECT_EQ(rig.sensors[0].name, "theta1");
  EXPECT_EQ(rig.sensors[0].lowest, -0.5);
  EXPECT_EQ(rig.sensors[0].highest, 0.5);
  EXPECT_EQ(rig.sensors[1].name, "theta1_rate");
  EXPECT_EQ(rig.sensors[1].lowest, -INFINITY);  // no limits: none checked
  EXPECT_EQ(rig.sensors[1].highest, INFINITY);
  EXPECT_EQ(rig.arm_when.condition, "abs(theta1) < 0.05 and abs(theta1_rate) < 0.2");
  EXPECT_EQ(rig.arm_when.where.line, 10);
  EXPECT_EQ(rig.arm_when.where.column, static_cast<int>(kLines[9].find('"')) + 1);
  EXPECT_DOUBLE_EQ(rig.arm_when.dwell, 0.020);
  EXPECT_TRUE(rig.arm_when.disarm_when_lost);
  EXPECT_DOUBLE_EQ(rig.max_saturated, 0.200);
}

TEST(RigFileInterlocks, WithoutThemNothingIsChecked) {
  std::string text;
  for (int i = 0; i < 9; ++i) text += kLines[i] + "\n";
  const RigSpec rig = load_rig_text(text, "plain.rig.yaml");
  EXPECT_TRUE(rig.arm_when.condition.empty());
  EXPECT_FALSE(rig.arm_when.disarm_when_lost);
  EXPECT_EQ(rig.max_saturated, INFINITY);
}

TEST(RigFileInterlocks, LimitsAndDwellTakeUnits) {
  const RigSpec rig = load_rig_text(
      text_with(6, "  - {channel: 0, port: \"plant.x[0]\", name: theta1, limits: [-30 deg, 30 deg]}") +
          "",
      "units.rig.yaml");
  EXPECT_NEAR(rig.sensors[0].highest, 30 * M_PI / 180, 1e-12);
  EXPECT_NEAR(rig.sensors[0].lowest, -30 * M_PI / 180, 1e-12);
  const RigSpec dwell = load_rig_text(
      text_with(10, "arm_when: {condition: \"theta1 > -1\", dwell: 0.5 s}"), "dwell.rig.yaml");
  EXPECT_DOUBLE_EQ(dwell.arm_when.dwell, 0.5);
  EXPECT_FALSE(dwell.arm_when.disarm_when_lost);
}

// The file with `bad`'s line replaced is refused at the token `bad.at`, with `bad.message`
// ("(accepted)": not refused).
void expect_placed(const BadInput& bad) {
  const std::string error = error_of(text_with(bad.line, bad.replacement));
  if (bad.message == "(accepted)") {
    EXPECT_EQ(error, "(accepted)") << bad.replacement;
    return;
  }
  const std::string place = "interlocks.rig.yaml:" + std::to_string(bad.line) + ":" +
                            std::to_string(bad.replacement.find(bad.at) + 1) + ": error: ";
  EXPECT_EQ(error.rfind(place + bad.message, 0), 0u) << bad.replacement << "\n  expected " << place << bad.message
                                                    << "\n  got      " << error;
}

// The rig-file catalogue of the interlocks' bad input.
TEST(RigFileInterlocks, BadInputIsPlaced) {
  const std::string sensor = "  - {channel: 0, port: \"plant.x[0]\", name: theta1, limits: ";
  const std::string arm = "arm_when: {condition: ";
  const std::vector<BadInput> catalogue = {
      // limits reversed, not finite, not a pair, not numbers of one unit
      {6, sensor + "[0.5, -0.5]}", "[0.5", "'limits' of sensor 'plant.x[0]' are reversed: the lowest value comes first"},
      {6, sensor + "[-0.5, 0.5 rad]} ", "[-0.5", "(accepted)"},
      {6, sensor + "[-.inf, 0.5]}", "-.inf", "'-.inf' is not a finite number"},
      {6, sensor + "[-0.5, .nan]}", ".nan", "'.nan' is not a finite number"},
      {6, sensor + "[0.5]}", "[0.5]", "'limits' must be [lowest, highest]"},
      {6, sensor + "[-1 rad, 1 s]}", "1 s", "'limits' is an angle, but '1 s' is a time"},
      // names
      {7, "  - {channel: 1, port: \"plant.x[1]\", name: theta1}", "theta1}", "sensor name 'theta1' is used twice"},
      {7, "  - {channel: 1, port: \"plant.x[1]\", name: 1rate}", "1rate", "sensor name '1rate' is not a name (a letter, then letters, digits or '_')"},
      // arm_when: unknown names, not boolean, unreadable, dwell
      {10, arm + "\"abs(theta3) < 0.05\", dwell: 20 ms}", "\"abs",
       "'arm_when' refers to 'theta3', which is not the name of a sensor (the sensors are named theta1, theta1_rate)"},
      {10, arm + "\"plant.x[0] < 0.05\", dwell: 20 ms}", "\"plant",
       "'arm_when' refers to 'plant', which is not the name of a sensor (the sensors are named theta1, theta1_rate)"},
      {10, arm + "\"theta1 + theta1_rate\", dwell: 20 ms}", "\"theta1",
       "'arm_when' must be a condition (comparisons joined by 'and' and 'or'): 'theta1 + theta1_rate' is not a "
       "comparison (use <, <=, > or >=)"},
      {10, arm + "\"abs(theta1) < 0.05 and theta1_rate\", dwell: 20 ms}", "\"abs",
       "'arm_when' must be a condition (comparisons joined by 'and' and 'or'): 'theta1_rate' is not a comparison "
       "(use <, <=, > or >=)"},
      {10, arm + "[theta1], dwell: 20 ms}", "[theta1]", "'condition' must be text"},
      {10, arm + "\"abs(theta1) < 0.05\", dwell: -5 ms}", "-5 ms", "'dwell' must not be negative"},
      {10, arm + "\"abs(theta1) < 0.05\", dwell: 5 V}", "5 V", "'dwell' is a time, but '5 V' is a voltage"},
      {10, arm + "\"abs(theta1) < 0.05\"}", "{condition", "missing 'dwell'"},
      {10, "arm_when: {dwell: 1 ms}", "{dwell", "missing 'condition'"},
      {10, arm + "\"abs(theta1) < 0.05\", dwell: 0 s, disarm_when_lost: maybe}", "maybe",
       "'disarm_when_lost' must be true or false"},
      {10, arm + "\"abs(theta1) < 0.05\", dwel: 1 ms}", "dwel", "unknown key 'dwel' in arm_when"},
      {10, "arm_when: \"abs(theta1) < 0.05\"", "\"abs", "'arm_when' must be {condition: ..., dwell: ..., disarm_when_lost: ...}"},
      // max_saturated
      {11, "max_saturated: 0 ms", "0 ms", "'max_saturated' must be positive"},
      {11, "max_saturated: -1", "-1", "'max_saturated' must be positive"},
      {11, "max_saturated: 200 V", "200 V", "'max_saturated' is a time, but '200 V' is a voltage"},
  };
  for (const BadInput& bad : catalogue) expect_placed(bad);
}

// `twin:` (rt --twin): every key read, and its bad input placed (line 11 replaced).
TEST(RigFileTwin, EveryKeyIsRead) {
  const RigSpec rig = load_rig_text(
      text_with(11, "twin: {resync: 250 ms, alarms: [{channel: theta1_rate, above: 0.2, for: 30 ms, stop: true}, "
                    "{channel: theta1, above: 1 deg}]}"),
      "twin.rig.yaml");
  EXPECT_DOUBLE_EQ(rig.twin.resync, 0.25);
  ASSERT_EQ(rig.twin.alarms.size(), 2u);
  EXPECT_EQ(rig.twin.alarms[0].sensor, 1);
  EXPECT_DOUBLE_EQ(rig.twin.alarms[0].above, 0.2);
  EXPECT_DOUBLE_EQ(rig.twin.alarms[0].duration, 0.03);
  EXPECT_TRUE(rig.twin.alarms[0].stop);
  EXPECT_EQ(rig.twin.alarms[1].sensor, 0);
  EXPECT_DOUBLE_EQ(rig.twin.alarms[1].above, M_PI / 180);
  EXPECT_EQ(rig.twin.alarms[1].duration, 0.0);
  EXPECT_FALSE(rig.twin.alarms[1].stop);
  EXPECT_EQ(load_rig_text(text_with(11, "twin: {resync: never}"), "t.yaml").twin.resync, 0.0);
  EXPECT_EQ(load_rig_text(text_with(11, "max_saturated: 1 s"), "t.yaml").twin.alarms.size(), 0u);
}

TEST(RigFileTwin, BadInputIsPlaced) {
  const std::string alarm = "twin: {alarms: [{channel: ";
  const std::vector<BadInput> catalogue = {
      {11, "twin: {resync: -1 s}", "-1 s", "'resync' must be a positive time or 'never'"},
      {11, "twin: {resync: 0}", "0}", "'resync' must be a positive time or 'never'"},
      {11, "twin: {resync: 5 V}", "5 V", "'resync' is a time, but '5 V' is a voltage"},
      {11, "twin: {resink: 1 s}", "resink", "unknown key 'resink' in twin"},
      {11, "twin: never", "never", "'twin' must be {resync: ..., alarms: [...]}"},
      {11, "twin: {command_delay: -1}", "-1", "'command_delay' must be a whole number of ticks in 0..1000"},
      {11, "twin: {command_delay: 1.5}", "1.5", "'command_delay' must be an integer"},
      {11, alarm + "theta3, above: 0.1}]}", "theta3", "a twin alarm's channel 'theta3' is not the name of a sensor"},
      {11, alarm + "theta1, above: -0.1}]}", "-0.1", "'above' must be positive"},
      {11, alarm + "theta1}]}", "{channel", "missing 'above'"},
      {11, alarm + "theta1, above: 0.1, for: -1 ms}]}", "-1 ms", "'for' must be a time >= 0"},
      {11, alarm + "theta1, above: 0.1, stop: yes please}]}", "yes please", "'stop' must be true or false"},
      {11, alarm + "theta1, above: 0.1, when: 1}]}", "when", "unknown key 'when' in a twin alarm"},
      {11, "twin: {alarms: {channel: theta1}}", "{channel", "'alarms' must be a list of {channel, above, for, stop}"},
  };
  for (const BadInput& bad : catalogue) expect_placed(bad);
}

// A condition muParser cannot read is placed at the condition, with muParser's reason.
TEST(RigFileInterlocks, AnUnreadableConditionIsPlacedWithMuParsersReason) {
  const std::string line = "arm_when: {condition: \"abs(theta1) < 0.05 * * 2\", dwell: 20 ms}";
  const std::string error = error_of(text_with(10, line));
  const std::string place = "interlocks.rig.yaml:10:" + std::to_string(line.find('"') + 1) + ": error: 'arm_when' must be a condition";
  EXPECT_EQ(error.rfind(place, 0), 0u) << error;
  EXPECT_NE(error.find("cannot read"), std::string::npos) << error;
}

// An interlock on a port the diagram does not have is placed at its channel, when the rig file
// meets the diagram (rt's HostLink, before anything is sent).
TEST(RigFileInterlocks, ALimitOnAnUnknownPortIsPlacedAtItsChannel) {
  BuildOptions on_rig;
  on_rig.on_rig = true;
  const std::vector<std::pair<std::string, std::string>> ports = {
      {"plnt.x[0]", "the diagram has no block 'plnt'"},
      {"plant.y[0]", "block 'plant' has no output 'y'"},
      {"plant.x[7]", "element 7 is beyond the width 4 of plant.x"}};
  for (const auto& [port, message] : ports) {
    std::string text = "rigflow_rig: 1\ntransport: {type: udp, port: 1}\nreplaces: [plant]\nsensors:\n";
    for (int i = 0; i < 4; ++i) text += "  - {channel: " + std::to_string(i) + ", port: \"plant.x[" + std::to_string(i) + "]\"}\n";
    text += "  - {channel: 4, port: \"" + port + "\", limits: [-1, 1]}\n";
    text += "actuators:\n  - {channel: 0, port: plant.V, limits: [-12, 12], safe: 0}\n";
    const RigSpec rig = load_rig_text(text, "port.rig.yaml");
    Diagram diagram = build_diagram(load_diagram_file(testing::source_path("diagrams/tlip_momentum.yaml")),
                                    standard_and_hwio_registry(), on_rig);
    CompileOptions compile;
    compile.replaced_blocks = bind_rig(rig, diagram, "tlip_momentum.yaml");
    const CompiledDiagram compiled(std::move(diagram), compile);
    const auto transport = open_transport(rig.transport, false);
    try {
      HostLink link(rig, compiled, *transport);
      ADD_FAILURE() << port << " was accepted";
    } catch (const UserError& e) {
      EXPECT_EQ(std::string(e.what()), "port.rig.yaml:9:5: error: " + message);
    }
  }
}

// A rig file's independent mistakes come in one message, each at its place; a condition naming
// the sensors is not judged when one of them could not be read (its error would only follow).
TEST(RigFileErrors, EveryIndependentMistakeIsReportedAtOnce) {
  std::vector<std::string> lines = kLines;
  lines[2] = "period: -1 ms";                                                            // line 3
  lines[8] = "  - {channel: 0, port: plant.V, scale: 1e-4, limits: [-12, 12], saf: 0}";  // line 9
  lines[10] = "max_saturated: 2 V";                                                      // line 11
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  const auto place = [&](int line, const std::string& token) {
    return "interlocks.rig.yaml:" + std::to_string(line) + ":" + std::to_string(lines[line - 1].find(token) + 1) +
           ": error: ";
  };
  const std::string error = error_of(text);
  const std::string expected_first = place(3, "-1 ms") + "'period' must be positive\n";
  EXPECT_EQ(error.rfind(expected_first, 0), 0u) << error;
  const size_t second = error.find(place(9, "saf:") + "unknown key 'saf'");
  const size_t third = error.find(place(11, "2 V") + "'max_saturated' is a time, but '2 V' is a voltage");
  EXPECT_NE(second, std::string::npos) << error;
  EXPECT_NE(third, std::string::npos) << error;
  EXPECT_LT(second, third);
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 2) << error;  // three lines

  lines = kLines;
  lines[6] = "  - {channel: 0, port: \"plant.x[1]\", name: theta1_rate}";  // line 7: channel 0 twice
  text.clear();
  for (const auto& line : lines) text += line + "\n";
  EXPECT_EQ(error_of(text), place(7, "{channel") + "channel 0 is used twice in 'sensors'");
}

}  // namespace rig_file_test
}  // namespace rigflow::hwio
