// hwio/rig_binding: how a diagram meets a rig file before it is compiled. The replaced blocks are
// found by name, every signal that crosses the boundary must go through a channel, and the
// emulator's command blocks are the ones that feed the actuator ports.
#include "hwio/rig_binding.h"

#include <gtest/gtest.h>

#include <string>

#include "framework/loader.h"
#include "hwio/register.h"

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

}  // namespace
}  // namespace rigflow::hwio
