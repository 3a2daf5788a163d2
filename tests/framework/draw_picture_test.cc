// What a diagram picture shows, before any layout: one node per block and per subsystem port,
// one wire per wire written (with the width building resolved), subsystems as nested groups,
// and the wires that close loops marked as feedback.
#include "framework/draw/picture.h"

#include <algorithm>

#include "hwio/register.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

struct Built {
  DiagramSpec spec;
  Diagram diagram;
  draw::DiagramPicture picture;
};

Built describe(const DiagramSpec& spec) {
  Built b{spec, build_diagram(spec, hwio::standard_and_hwio_registry()), {}};
  b.picture = draw::describe_picture(b.spec, b.diagram);
  return b;
}

const draw::PictureWire& wire_written(const draw::DiagramPicture& picture, const std::string& text) {
  auto it = std::find_if(picture.wires.begin(), picture.wires.end(),
                         [&](const draw::PictureWire& w) { return w.text == text; });
  if (it == picture.wires.end()) throw std::runtime_error("no wire " + text);
  return *it;
}

TEST(DrawPicture, FirstOrderLagHasOneFeedbackWire) {
  // u -> error -> rate -> y, and y back into error: only that last wire closes the loop.
  Built b = describe(load_diagram_file(source_path("diagrams/first_order_lag.yaml")));
  ASSERT_EQ(b.picture.nodes.size(), 4u);
  ASSERT_EQ(b.picture.wires.size(), 4u);
  EXPECT_TRUE(b.picture.groups.empty());
  for (const auto& w : b.picture.wires) EXPECT_EQ(w.feedback, w.text == "y.out -> error.in1") << w.text;
  for (const auto& w : b.picture.wires) EXPECT_EQ(w.width, 1) << w.text;
  for (const auto& w : b.picture.wires) EXPECT_EQ(w.label, "") << w.text;
}

TEST(DrawPicture, MomentumBalancingLoopClosesAtThePlantInput) {
  // Paper 000 Fig. 4: G -> P -> K -> G. The plant is fed only by the controller, so the
  // search starts at the plant (the first block) and the controller's output is the feedback.
  Built b = describe(load_diagram_file(source_path("diagrams/tlip_momentum.yaml")));
  ASSERT_EQ(b.picture.wires.size(), 7u);  // counted in the file
  for (const auto& w : b.picture.wires) EXPECT_EQ(w.feedback, w.text == "controller.u -> plant.V") << w.text;
  // The plant state has four elements (theta1, theta1', theta2, theta2'): the mux output carries 4.
  EXPECT_EQ(wire_written(b.picture, "measured.out -> controller.x").width, 4);
  EXPECT_EQ(wire_written(b.picture, "measured.out -> controller.x").label, "4");
  EXPECT_EQ(wire_written(b.picture, "plant.x[1] -> gyro.in").width, 1);
  EXPECT_EQ(wire_written(b.picture, "plant.x[1] -> gyro.in").label, "[1]");
  EXPECT_EQ(wire_written(b.picture, "controller.u -> plant.V").label, "");
  const auto& gyro = wire_written(b.picture, "plant.x[1] -> gyro.in");
  const auto& plant = b.picture.nodes[gyro.from_node];
  EXPECT_EQ(plant.id, "plant");
  EXPECT_EQ(plant.type, "tlip");
  EXPECT_EQ(plant.outputs[gyro.from_port], "x");
  EXPECT_EQ(b.picture.nodes[gyro.to_node].inputs[gyro.to_port], "in");
}

TEST(DrawPicture, SubsystemsBecomeNestedGroupsWithTheirPortsAsNodes) {
  Built b = describe(load_diagram_file(source_path("tests/diagrams/draw/nested_subsystems.yaml")));
  std::vector<std::string> groups;
  for (const auto& g : b.picture.groups) groups.push_back(g.id + "<" + g.parent);
  EXPECT_EQ(groups, (std::vector<std::string>{"lags<", "lags/a<lags", "lags/b<lags", "picked<"}));
  // Wires as written: 4 at the top, 4 in two_lags, 5 in each lag, 3 in pick.
  EXPECT_EQ(b.picture.wires.size(), 21u);
  // Blocks: source, vector, total, 3 in each lag, scale; ports: two_lags u/y/middle, each lag u/y,
  // pick u/y/first.
  EXPECT_EQ(b.picture.nodes.size(), 3u + 6u + 1u + 3u + 4u + 3u);
  // Widths through subsystem ports: vector is [1, 2, 3]; pick selects u[1:3] and scales it.
  EXPECT_EQ(wire_written(b.picture, "vector.out -> picked.u").label, "3");
  EXPECT_EQ(wire_written(b.picture, "picked.u[1:3] -> picked/scale.in").width, 2);
  EXPECT_EQ(wire_written(b.picture, "picked.u[1:3] -> picked/scale.in").label, "[1:3]");
  EXPECT_EQ(wire_written(b.picture, "picked/scale.out -> picked.y").width, 2);
  EXPECT_EQ(wire_written(b.picture, "picked.u[0] -> picked.first").label, "[0]");
  EXPECT_EQ(wire_written(b.picture, "lags/a.y -> lags/b.u").width, 1);
  // Each lag's loop closes where its state feeds the error back; nothing else runs backwards.
  for (const auto& w : b.picture.wires)
    EXPECT_EQ(w.feedback, w.text == "lags/a/state.out -> lags/a/error.in1" ||
                              w.text == "lags/b/state.out -> lags/b/error.in1")
        << w.text;
  const auto& into_pick = wire_written(b.picture, "vector.out -> picked.u");
  const auto& port = b.picture.nodes[into_pick.to_node];
  EXPECT_TRUE(port.is_subsystem_port);
  EXPECT_TRUE(port.is_subsystem_input);
  EXPECT_EQ(port.group, "picked");
  EXPECT_EQ(port.title, "u");
  EXPECT_EQ(into_pick.to_port, -1);
  const auto& state = b.picture.nodes[wire_written(b.picture, "lags/b/rate.out -> lags/b/state.in").to_node];
  EXPECT_EQ(state.group, "lags/b");
  EXPECT_EQ(state.title, "state");
  EXPECT_EQ(state.type, "integrator");
}

}  // namespace
}  // namespace rigflow::testing
