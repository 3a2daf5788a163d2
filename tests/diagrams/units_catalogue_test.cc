// The catalogue of unit mistakes in tests/diagrams/unit_mistakes/: each file holds one value of
// the wrong dimension, in a block parameter, in `simulation:`, in a rig file or in a sweep file,
// or a wire or log entry whose units do not fit. The error must point at the value or the wire
// (file:line:col) and name both the dimension (or unit) expected and the one given. Also: every diagram, rig file and sweep file in diagrams/ still loads, and every
// parameter of every block type states its dimension.
#include <filesystem>
#include <set>

#include "framework/diagram.h"
#include "framework/sweep/sweep_spec.h"
#include "hwio/register.h"
#include "hwio/rig_file.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

struct Mistake {
  std::string file;  // under tests/diagrams/unit_mistakes/: *.rig.yaml, *.sweep.yaml or a diagram
  int line, column;  // where the error must point (the value's first character)
  std::vector<std::string> fragments;  // each must appear in the message
};

const std::vector<Mistake>& unit_mistakes() {
  static const std::vector<Mistake> mistakes = {
{"step_time_in_volts.yaml", 3, 25, {"block 'u'", "'time' is a time", "'2 V' is a voltage"}},
      {"sine_frequency_in_rad_per_s.yaml", 3, 30, {"'frequency' is a frequency", "'10 rad/s' is an angular rate"}},
      {"sine_phase_in_seconds.yaml", 3, 26, {"'phase' is an angle", "'1 s' is a time"}},
      {"sine_frequency_no_space_deg.yaml", 3, 30, {"'frequency' is a frequency", "'90deg' is an angle"}},
      {"unit_delay_period_in_degrees.yaml", 4, 33, {"'period' is a time", "an angle"}},
      {"zero_order_hold_offset_in_volts.yaml", 4, 53, {"'offset' is a time", "'2 V' is a voltage"}},
      {"tlip_mass_in_metres.yaml", 4, 27, {"'m1' is a mass", "'2 m' is a length"}},
      {"tlip_torque_constant_in_volts.yaml", 4, 27, {"'Kt' is a quantity in kg*m^2/(s^2*A)", "'0.5 V' is a voltage"}},
      {"tlip_inertia_in_kilograms.yaml", 4, 27, {"'J1' is an inertia", "'0.01 kg' is a mass"}},
      {"bicycle_speed_in_rad_per_s.yaml", 4, 40, {"'speed' is a speed", "'5 rad/s' is an angular rate"}},
      {"propeller_time_constant_in_hertz.yaml", 4, 49, {"'time_constant' is a time", "'20 Hz' is a frequency"}},
      {"saturation_limits_disagree.yaml", 4, 45, {"'upper' must be in the unit of 'lower' (a time)", "'5 m/s' is a speed"}},
      {"step_levels_disagree.yaml", 3, 39, {"'after' must be in the unit of 'before' (a voltage)", "'2 A' is a current"}},
      {"motor_limit_in_amperes.yaml", 4, 46, {"'limit' is a voltage", "'12 A' is a current"}},
      {"gyro_range_in_hertz.yaml", 4, 59, {"'range' is an angular rate", "'5 Hz' is a frequency"}},
      {"encoder_offset_in_seconds.yaml", 4, 67, {"'offset' is an angle", "'1 s' is a time"}},
      {"step_time_from_a_frequency.yaml", 5, 25, {"'time' is a time", "'1/tau' is a frequency"}},
      {"parameter_adds_time_and_angle.yaml", 5, 9, {"cannot add a time and an angle"}},
      {"subsystem_instance_value_in_degrees.yaml", 4, 74, {"subsystem 'lag'", "'tau' is a time", "'5 deg' is an angle"}},
      {"t_end_in_degrees.yaml", 6, 21, {"'t_end' is a time", "'5 deg' is an angle"}},
      {"t_end_in_hertz.yaml", 6, 21, {"'t_end' is a time", "'1 Hz' is a frequency"}},
      {"dt_out_in_metres.yaml", 6, 34, {"'dt_out' is a time", "'10 mm' is a length"}},
      {"max_step_in_volts.yaml", 8, 22, {"'max_step' is a time", "'1 V' is a voltage"}},
      {"fixed_step_in_degrees.yaml", 8, 31, {"'step' is a time", "'1deg' is an angle"}},
      {"rtol_in_seconds.yaml", 8, 18, {"'rtol' is dimensionless", "'1e-6 s' is a time"}},
      {"t_end_from_an_angle_parameter.yaml", 8, 21, {"'t_end' is a time", "'2*T' is an angle"}},
      {"rig_period_in_degrees.rig.yaml", 3, 9, {"'period' is a time", "'5 deg' is an angle"}},
      {"rig_watchdog_in_volts.rig.yaml", 6, 11, {"'watchdog' is a time", "'1 V' is a voltage"}},
      {"rig_sensor_timeout_in_hertz.rig.yaml", 6, 17, {"'sensor_timeout' is a time", "'50 Hz' is a frequency"}},
      {"rig_heartbeat_in_metres.rig.yaml", 6, 12, {"'heartbeat' is a time", "'1 m' is a length"}},
      {"rig_limits_disagree.rig.yaml", 5, 49, {"'limits' is a voltage", "'12 s' is a time"}},
      {"rig_rate_limit_not_a_rate.rig.yaml", 5, 68, {"'rate_limit' is a voltage per second", "'100 V' is a voltage"}},
      {"rig_safe_value_in_seconds.rig.yaml", 5, 84, {"'safe' is a voltage", "'0 s' is a time"}},
      {"rig_stuck_timeout_in_degrees.rig.yaml", 7, 53, {"'stuck_timeout' is a time", "'2 deg' is an angle"}},
      {"sweep_t_end_in_degrees.sweep.yaml", 3, 8, {"'t_end' is a time", "'10 deg' is an angle"}},
      {"sweep_grid_ends_disagree.sweep.yaml", 4, 31, {"variable 'T'", "'to' is a time", "'1 V' is a voltage"}},
      {"sweep_sets_a_time_to_an_angle.sweep.yaml", 6, 8, {"'tau' is a time", "'2*A' is an angle"}},
      // a block parameter set by a sweep is checked against the dimension its block documents
      {"sweep_sets_a_step_time_to_a_voltage.sweep.yaml", 6, 11, {"'u.time' is a time", "'level' is a voltage"}},
      {"sweep_settled_by_in_volts.sweep.yaml", 8, 51, {"metric 'ok'", "'by' is a time", "'8 V' is a voltage"}},
      {"sweep_samples_in_seconds.sweep.yaml", 6, 10, {"'samples' is dimensionless", "'10 s' is a time"}},
      // across wires (docs/yaml.md, "Units on ports and wires"): the error is at the wire, and
      // names both ends and both units
      {"wire_rate_into_motor_voltage.yaml", 6, 5, {"controller.out carries rad/s, but plant.V expects V"}},
      {"wire_angle_into_gyro_rate.yaml", 8, 5, {"plant.x[0] carries rad, but gyro.rate expects rad/s"}},
      {"wire_sum_of_angle_and_voltage.yaml", 9, 5,
       {"volts.out carries V, but error.in0 carries rad", "the inputs of 'error' must have one unit"}},
      {"wire_integrated_rate_into_gyro.yaml", 10, 5, {"integral.out carries rad, but gyro.rate expects rad/s"}},
      {"wire_gain_with_unit_into_motor.yaml", 7, 5, {"k.out carries kg*m^2*rad/(s^4*A), but plant.V expects V"}},
      {"wire_through_mux_and_demux.yaml", 11, 5, {"split.out0 carries rad/s, but plant.V expects V"}},
      {"wire_bicycle_lean_into_steer_torque.yaml", 7, 5, {"bike.lean carries rad, but bike.steer_torque expects N*m"}},
      {"wire_saturated_rate_into_motor.yaml", 7, 5, {"clip.out carries rad/s, but plant.V expects V"}},
      {"wire_step_in_degrees_into_motor.yaml", 8, 5, {"kick.out carries rad, but plant.V expects V"}},
      {"log_unit_disagrees_with_port.yaml", 8, 6, {"the log entry gives plant.x[3] the unit V, but it carries rad/s"}},
  };
  return mistakes;
}

std::string mistake_path(const std::string& file) { return source_path("tests/diagrams/unit_mistakes/" + file); }

bool ends_with(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// Reads the file as what it is, as the rigflow command would (blocks built with the hwio ones).
void load(const std::string& path) {
  if (ends_with(path, ".rig.yaml")) {
    hwio::load_rig_file(path);
  } else if (ends_with(path, ".sweep.yaml")) {
    sweep::load_sweep_file(path, &hwio::standard_and_hwio_registry());
  } else {
    build_diagram(load_diagram_file(path), hwio::standard_and_hwio_registry());
  }
}

class UnitMistake : public ::testing::TestWithParam<Mistake> {};

TEST_P(UnitMistake, ErrorNamesThePlaceAndBothDimensions) {
  const Mistake& mistake = GetParam();
  const std::string path = mistake_path(mistake.file);
  try {
    load(path);
    FAIL() << mistake.file << " was accepted";
  } catch (const UserError& error) {
    const std::string prefix =
        path + ":" + std::to_string(mistake.line) + ":" + std::to_string(mistake.column) + ": error: ";
    EXPECT_EQ(std::string(error.what()).rfind(prefix, 0), 0u) << "expected " << prefix << "\n got " << error.what();
    for (const auto& fragment : mistake.fragments)
      EXPECT_NE(error.message().find(fragment), std::string::npos) << "missing '" << fragment << "' in: " << error.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, UnitMistake, ::testing::ValuesIn(unit_mistakes()),
                         [](const ::testing::TestParamInfo<Mistake>& mistake) {
                           std::string name = mistake.param.file.substr(0, mistake.param.file.find('.'));
                           return name;
                         });

// Every file in the folder has an entry (but the sweeps' correct diagram), and there are enough.
TEST(UnitMistakeCatalogue, EveryFileIsChecked) {
  std::set<std::string> listed;
  for (const auto& mistake : unit_mistakes()) listed.insert(mistake.file);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("tests/diagrams/unit_mistakes"))) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".yaml" || name == "sweep_target.yaml") continue;
    ++files;
    EXPECT_TRUE(listed.count(name)) << name << " has no entry in the catalogue";
  }
  EXPECT_EQ(files, static_cast<int>(listed.size()));
  EXPECT_GE(files, 25);
  int rigs = 0, sweeps = 0;
  for (const auto& name : listed) rigs += ends_with(name, ".rig.yaml"), sweeps += ends_with(name, ".sweep.yaml");
  EXPECT_GE(rigs, 4);
  EXPECT_GE(sweeps, 4);
  int wires = 0;
  for (const auto& name : listed) wires += name.rfind("wire_", 0) == 0;
  EXPECT_GE(wires, 8);
}

// A --set value has no place in a file: the error names the option, and both dimensions.
TEST(UnitMistakeOnTheCommandLine, SetValueOfTheWrongDimension) {
  LoadOptions options;
  options.overrides = {{"tau", "5deg"}};
  try {
    load_diagram_file(source_path("diagrams/first_order_lag.yaml"), options);
    FAIL() << "accepted";
  } catch (const UserError& error) {
    EXPECT_EQ(std::string(error.what()), "error: --set tau: 'tau' is a time, but '5deg' is an angle");
  }
}

TEST(UnitMistakeOnTheCommandLine, BareSetValueKeepsTheDeclaredDimension) {
  LoadOptions options;
  options.overrides = {{"tau", "0.2"}};
  const DiagramSpec spec = load_diagram_file(source_path("diagrams/first_order_lag.yaml"), options);
  EXPECT_EQ(spec.scope->scalars().at("tau"), 0.2);
  EXPECT_EQ(spec.scope->dimension("tau"), dimension::kTime);
}

// What is in diagrams/ is correct, so the checks must accept all of it.
TEST(UnitsInTheRepository, EveryDiagramRigAndSweepFileStillLoads) {
  int diagrams = 0, rigs = 0, sweeps = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(source_path("diagrams"))) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string path = entry.path().string();
    SCOPED_TRACE(path);
    const std::string text = file_text(path);
    if (text.find("rigflow_rig: 1") != std::string::npos) {
      EXPECT_NO_THROW(hwio::load_rig_file(path));
      ++rigs;
    } else if (text.find("rigflow_sweep: 1") != std::string::npos) {
      EXPECT_NO_THROW(sweep::load_sweep_file(path));
      ++sweeps;
    } else {
      EXPECT_NO_THROW(build_diagram(load_diagram_file(path), hwio::standard_and_hwio_registry()));
      ++diagrams;
    }
  }
  EXPECT_GE(diagrams, 14);
  EXPECT_GE(rigs, 3);
  EXPECT_GE(sweeps, 1);
}

TEST(UnitsInTheRegistry, EveryBlockParameterStatesItsDimension) {
  const BlockRegistry& registry = hwio::standard_and_hwio_registry();
  int checked = 0;
  for (const auto& type : registry.types()) {
    for (const auto& p : registry.doc(type).parameters) {
      EXPECT_FALSE(p.dimension.empty()) << type << "." << p.name << " states no dimension";
      EXPECT_NO_THROW(documented_dimension(p)) << type << "." << p.name;
      ++checked;
    }
  }
  for (const auto& p : common_block_keys()) EXPECT_FALSE(p.dimension.empty()) << p.name;
  EXPECT_GT(checked, 150);
}

}  // namespace
}  // namespace rigflow::testing
