// hwio/rig_binding: how a diagram meets a rig file before it is compiled. The replaced blocks are
// found by name, every signal that crosses the boundary must go through a channel, and the
// emulator's command blocks are the ones that feed the actuator ports.
#include "hwio/rig_binding.h"

#include <gtest/gtest.h>

#include <string>

#include "framework/loader.h"
#include "hwio/register.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace {

// A controller reading both elements of the plant's output; the plant's input is a mux of a
// constant command and the controller's output.
Diagram loop_diagram() {
  return build_diagram(load_diagram_text("rigflow: 1\nname: binding\nblocks:\n"
                                         "  command: {type: constant, value: 0}\n"
                                         "  plant: {type: integrator, x0: [0, 0]}\n"
                                         "  controller: {type: gain, k: [[1, 2]]}\n"
                                         "  drive: {type: mux, inputs: 2}\n"
                                         "wires:\n"
                                         "  - command.out -> drive.in0\n"
                                         "  - controller.out -> drive.in1\n"
                                         "  - drive.out -> plant.in\n"
                                         "  - plant.out -> controller.in\n",
                                         "binding.yaml"),
                       standard_and_hwio_registry());
}

RigChannelSpec channel(int index, const std::string& block, const std::string& port, int element) {
  RigChannelSpec c;
  c.channel = index;
  c.block = block;
  c.port = port;
  c.element = element;
  c.where = SourceLocation{"rig.yaml", 10 + index, 5};
  return c;
}

RigSpec full_rig() {
  RigSpec rig;
  rig.file = "rig.yaml";
  rig.replaces = {"plant"};
  rig.sensors = {channel(0, "plant", "out", 0), channel(1, "plant", "out", 1)};
  rig.actuators = {channel(0, "plant", "in", 0), channel(1, "plant", "in", 1)};
  return rig;
}

std::string error_of(const RigSpec& rig, const Diagram& diagram) {
  try {
    bind_rig(rig, diagram, "binding.yaml");
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(RigBinding, ACompleteBindingGivesTheReplacedBlocks) {
  const Diagram diagram = loop_diagram();
  const std::vector<int> replaced = bind_rig(full_rig(), diagram, "binding.yaml");
  ASSERT_EQ(replaced.size(), 1u);
  EXPECT_EQ(replaced[0], diagram.block_index("plant"));
}

TEST(RigBinding, AnUnknownReplacedBlockIsNamed) {
  RigSpec rig = full_rig();
  rig.replaces = {"plant", "motor"};
  const std::string error = error_of(rig, loop_diagram());
  EXPECT_NE(error.find("rig.yaml"), std::string::npos) << error;
  EXPECT_NE(error.find("'replaces' names 'motor', which binding.yaml does not have"), std::string::npos) << error;
}

TEST(RigBinding, AnUnmeasuredReplacedOutputIsAnError) {
  RigSpec rig = full_rig();
  rig.sensors.pop_back();  // plant.out[1] is read by the controller but measured by no channel
  const std::string error = error_of(rig, loop_diagram());
  EXPECT_NE(error.find("controller.in reads plant.out[1], which the hardware replaces, but no sensor channel"),
            std::string::npos)
      << error;
}

TEST(RigBinding, AnUnsentCommandIsAnError) {
  RigSpec rig = full_rig();
  rig.actuators.pop_back();  // the mux drives plant.in[1], which no channel sends
  const std::string error = error_of(rig, loop_diagram());
  EXPECT_NE(error.find("drive.out drives plant.in[1], which the hardware replaces, but no actuator channel"),
            std::string::npos)
      << error;
}

TEST(RigBinding, TheEmulatorReplacesTheBlocksFeedingTheActuatorPorts) {
  const Diagram diagram = loop_diagram();
  const std::vector<int> blocks = command_source_blocks(full_rig(), diagram);
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0], diagram.block_index("drive"));
  EXPECT_EQ(blocks[1], diagram.block_index("drive"));
  RigSpec rig = full_rig();
  rig.actuators[1].port = "torque";
  try {
    command_source_blocks(rig, diagram);
    FAIL() << "an actuator on an input the plant does not have was accepted";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("rig.yaml:11:5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no input 'torque'"), std::string::npos) << e.what();
  }
}

// A channel's scale may carry a unit (`scale: 1e-6 rad`); it must fit the port it binds: the
// pendulum's state is [rad, rad/s, rad, rad/s] and its input V is in volts (blocks/plants/tlip.cc).
TEST(RigBinding, AScaleWithAUnitMustFitThePortItBinds) {
  BuildOptions on_rig;
  on_rig.on_rig = true;
  const Diagram diagram = build_diagram(load_diagram_file(testing::source_path("diagrams/tlip_momentum.yaml")),
                                        standard_and_hwio_registry(), on_rig);
  const auto rig_with = [](const std::string& x1_scale, const std::string& v_scale) {
    return load_rig_text("rigflow_rig: 1\n"
                         "transport: {type: udp, port: 47400}\n"
                         "replaces: [plant]\n"
                         "sensors:\n"
                         "  - {channel: 0, port: \"plant.x[0]\", scale: 1e-6 rad}\n"
                         "  - {channel: 1, port: \"plant.x[1]\", scale: " + x1_scale + "}\n"
                         "  - {channel: 2, port: \"plant.x[2]\", scale: 1e-6}\n"
                         "  - {channel: 3, port: \"plant.x[3]\", scale: 1e-6 deg/s}\n"
                         "actuators:\n"
                         "  - {channel: 0, port: plant.V, scale: " + v_scale + ", limits: [-12, 12], safe: 0}\n",
                         "units.rig.yaml");
  };
  EXPECT_EQ(error_of(rig_with("1e-6 rad/s", "1e-4 V"), diagram), "");
  EXPECT_EQ(error_of(rig_with("1e-6 rad", "1e-4 V"), diagram),
            "units.rig.yaml:6:45: error: 'scale' is an angle ('1e-6 rad'), but plant.x[1] carries rad/s");
  EXPECT_EQ(error_of(rig_with("1e-6 rad/s", "1e-4 A"), diagram),
            "units.rig.yaml:10:40: error: 'scale' is a current ('1e-4 A'), but plant.V[0] expects V");
}

}  // namespace
}  // namespace rigflow::hwio
