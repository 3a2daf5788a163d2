// Units on ports and wires (framework/signal_units.h): declared units are parsed, carried along
// wires and through the blocks that keep or combine them, and unknown units stay unknown and
// raise nothing. The refusals themselves are in the catalogue, tests/diagrams/unit_mistakes/
// (units_catalogue_test.cc).
#include "framework/signal_units.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "framework/diagram.h"
#include "framework/loader.h"
#include "hwio/register.h"

namespace rigflow {
namespace {

using namespace dimension;

Diagram build(const std::string& text) {
  return build_diagram(load_diagram_text(text, "units.yaml"), hwio::standard_and_hwio_registry());
}

ElementUnits output(const Diagram& d, const std::string& block, const std::string& port) {
  const int b = d.block_index(block);
  return d.output_units(b, d.block(b).output_index(port));
}

TEST(DeclaredUnits, OneForAllOneEachOrNone) {
  EXPECT_EQ(declared_units("", 3), ElementUnits(3));
  EXPECT_EQ(declared_units("V", 2), (ElementUnits{kVoltage, kVoltage}));
  EXPECT_EQ(declared_units("rad, rad/s", 2), (ElementUnits{kAngle, kAngularRate}));
  EXPECT_EQ(declared_units("1", 1), (ElementUnits{kNone}));
  EXPECT_THROW(declared_units("rad, rad/s", 3), std::logic_error);  // a list of the wrong length
  EXPECT_THROW(check_unit_declaration("deg"), std::logic_error);    // not SI
  EXPECT_THROW(check_unit_declaration("furlong"), std::logic_error);
}

TEST(UnitsText, NamesTheUnitsReadably) {
  EXPECT_EQ(unit_symbol(kVoltage), "V");
  EXPECT_EQ(unit_symbol(Dimension{2, 1, -2, 0, 0}), "N*m");
  EXPECT_EQ(unit_symbol(kAngularRate), "rad/s");
  EXPECT_EQ(unit_symbol(kVoltage * kTime), "V*s");  // not kg*m^2/(s^2*A)
  EXPECT_EQ(unit_symbol(kVoltage / kTime), "V/s");
  EXPECT_EQ(units_text({kAngle, kAngle}), "rad");
  EXPECT_EQ(units_text({kAngle, std::nullopt, kAngularRate}), "rad, ?, rad/s");
  EXPECT_EQ(units_text(ElementUnits(2)), "");
}

// The pendulum's state is declared [rad, rad/s, rad, rad/s]; a selection keeps the elements'
// units, as does a selector, a saturation keeps its input's, an integrator multiplies by a second, and a gain whose
// k is written with a unit multiplies by it.
TEST(SignalUnits, FlowFromDeclaredPortsThroughBlocks) {
  const Diagram d = build(R"(rigflow: 1
blocks:
  plant: {type: tlip}
  u: {type: constant, value: 0}
  clip: {type: saturation, lower: -1, upper: 1}
  angle: {type: integrator}
  k: {type: gain, k: 2 V/rad}
  join: {type: mux, inputs: 2}
  split: {type: demux, widths: [1, 1]}
  pick: {type: selector, indices: [3, 0]}
wires:
  - plant.x -> pick.in
  - u.out -> plant.V
  - plant.x[1] -> clip.in
  - clip.out -> angle.in
  - plant.x[2] -> k.in
  - k.out -> join.in0
  - angle.out -> join.in1
  - join.out -> split.in
)");
  EXPECT_EQ(output(d, "plant", "x"), (ElementUnits{kAngle, kAngularRate, kAngle, kAngularRate}));
  EXPECT_EQ(output(d, "clip", "out"), (ElementUnits{kAngularRate}));
  EXPECT_EQ(output(d, "angle", "out"), (ElementUnits{kAngle}));  // rad/s times s
  EXPECT_EQ(output(d, "k", "out"), (ElementUnits{kVoltage}));     // V/rad times rad
  EXPECT_EQ(output(d, "join", "out"), (ElementUnits{kVoltage, kAngle}));
  EXPECT_EQ(output(d, "split", "out0"), (ElementUnits{kVoltage}));
  EXPECT_EQ(output(d, "split", "out1"), (ElementUnits{kAngle}));
  EXPECT_EQ(output(d, "pick", "out"), (ElementUnits{kAngularRate, kAngle}));
  EXPECT_EQ(output(d, "u", "out"), ElementUnits(1));  // a bare 0: unknown
  // An input reports its declared unit.
  const int plant = d.block_index("plant");
  EXPECT_EQ(d.input_units(plant, 0), (ElementUnits{kVoltage}));
}

// Where a unit is unknown nothing is refused: a bare gain (an LQR-like feedback, volts per
// radian unstated) from the state into the motor voltage, and a sum of a known and an unknown.
TEST(SignalUnits, UnknownUnitsRaiseNothing) {
  const Diagram d = build(R"(rigflow: 1
parameters: {level: 0.2}
blocks:
  plant: {type: tlip}
  k: {type: gain, k: [[-1, -2, -3, -4]]}
  offset: {type: constant, value: level}
  total: {type: sum, signs: "++"}
wires:
  - plant.x -> k.in
  - k.out -> total.in0
  - offset.out -> total.in1
  - total.out -> plant.V
)");
  EXPECT_EQ(output(d, "k", "out"), ElementUnits(1));
  EXPECT_EQ(output(d, "total", "out"), ElementUnits(1));
}

// A source's unit comes from its parameter, through a diagram parameter's unit too; the sum
// then carries it.
TEST(SignalUnits, SourcesTakeTheirParametersUnits) {
  const Diagram d = build(R"(rigflow: 1
parameters: {push: 2 V}
blocks:
  kick: {type: step, time: 0.1 s, after: push}
  wave: {type: sine, amplitude: 0.5 V, frequency: 1 Hz}
  total: {type: sum, signs: "+-"}
  plant: {type: tlip}
wires:
  - kick.out -> total.in0
  - wave.out -> total.in1
  - total.out -> plant.V
)");
  EXPECT_EQ(output(d, "kick", "out"), (ElementUnits{kVoltage}));
  EXPECT_EQ(output(d, "wave", "out"), (ElementUnits{kVoltage}));
  EXPECT_EQ(output(d, "total", "out"), (ElementUnits{kVoltage}));
}

// SI leaves the radian out: a dimensionless value fits where an angle is declared, as for
// parameters (docs/yaml.md, "Radians"); an angle never fits where none is.
TEST(SignalUnits, ADimensionlessSignalFitsAnAngleButNotTheOtherWayRound) {
  EXPECT_NO_THROW(build(R"(rigflow: 1
blocks:
  plant: {type: tlip}
  u: {type: constant, value: 0}
  servo: {type: steering_output, limit: 0.5 rad, period: 10 ms}
  ratio: {type: constant, value: 50 %}
wires:
  - u.out -> plant.V
  - ratio.out -> servo.angle
)"));
  EXPECT_THROW(build(R"(rigflow: 1
blocks:
  tilt: {type: constant, value: 0.1 rad}
  esc: {type: esc_output, period: 10 ms}
wires:
  - tilt.out -> esc.throttle
)"),
               UserError);
}

}  // namespace
}  // namespace rigflow
