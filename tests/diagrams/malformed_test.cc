// The catalogue of malformed diagrams in tests/diagrams/malformed/: each file has one fault, and
// the error must point at the exact place (file:line:col) and say what is wrong. The positions
// below were worked out by reading each file, not taken from the program's output.
#include <filesystem>
#include <set>

#include "hwio/register.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

struct Fault {
  std::string file;       // under tests/diagrams/malformed/
  int line, column;       // where the error must point
  std::vector<std::string> fragments;  // each must appear in the message
  std::string reported_file = "";      // when the fault is in another file (a subsystem)
};

const std::vector<Fault>& catalogue() {
  static const std::vector<Fault> faults = {
      // --- the file itself ---
      {"bad_yaml_syntax.yaml", 4, 4, {"invalid YAML", "'{' is not closed"}},
      {"missing_version.yaml", 1, 1, {"missing 'rigflow: 1'"}},
      {"wrong_version.yaml", 1, 10, {"unsupported schema version '2'", "'rigflow: 1'"}},
      {"unknown_top_level_key.yaml", 5, 1, {"unknown key 'wries' in diagram", "did you mean 'wires'?"}},
      {"no_blocks_section.yaml", 1, 1, {"no 'blocks' section"}},
      // --- blocks ---
      {"unknown_block_type.yaml", 4, 13, {"unknown block type 'integrater'", "did you mean 'integrator'?"}},
      {"unknown_block_parameter.yaml", 4, 19, {"unknown key 'kk' for block 'k' of type 'gain'", "did you mean 'k'?"}},
      {"missing_required_parameter.yaml", 4, 6, {"block 'k'", "missing required parameter 'k'"}},
      {"block_without_type.yaml", 3, 3, {"block 'u' has no 'type'"}},
      {"duplicate_block_name.yaml", 4, 3, {"block name 'u' is used twice"}},
      {"invalid_block_name.yaml", 3, 3, {"invalid block name 'input-signal'"}},
      {"block_rejects_its_parameters.yaml", 4, 3, {"block 'y'", "'lower' must be below 'upper'"}},
      {"restitution_out_of_range.yaml", 4, 3, {"block 'ball'", "'restitution' must lie in [0, 1]"}},
      {"lookup_table_breakpoints_not_increasing.yaml", 4, 42,
       {"block 'map'", "'breakpoints' must be strictly increasing", "element 2 (1) does not exceed the one before it (1)"}},
      {"lookup_table_shape_mismatch.yaml", 8, 12, {"block 'map'", "'table' is 2 x 2 but the breakpoints make it 2 x 3"}},
      {"lookup_table_file_wrong_shape.yaml", 6, 17,
       {"block 'map'", "data/short_row.csv:3:1: row has 3 fields, the header has 4"}},
      {"from_file_missing_file.yaml", 4, 30, {"block 'u'", "cannot read", "data/no_such_recording.csv", "no such file"}},
      {"from_file_missing_column.yaml", 7, 22,
       {"block 'u'", "no column 'angel'", "(did you mean 'angle'?)", "its columns are t, speed, angle"}},
      {"from_file_unsorted_time.yaml", 6, 11,
       {"block 'u'", "the time column 't'", "must be strictly increasing: 0.4 at", "data/unsorted_time.csv:4",
        "does not exceed 0.5 at"}},
      {"filter_cutoff_above_nyquist.yaml", 4, 31,
       {"block 'f'", "'cutoff': the frequency 60 Hz is at or above the Nyquist frequency 50 Hz of the period 0.01 s"}},
      {"filter_order_out_of_range.yaml", 4, 42, {"block 'f'", "'order' must lie in 1..8, not 9"}},
      {"noise_without_seed.yaml", 4, 6, {"block 'w'", "a noise block needs a 'seed', so that its runs can be repeated"}},
      {"pid_anti_windup_without_limits.yaml", 4, 38, {"block 'c'", "'anti_windup' needs output limits ('lower', 'upper')"}},
      {"repeating_sequence_times_not_increasing.yaml", 4, 40,
       {"block 'u'", "'times' must be strictly increasing", "element 2 (1) does not exceed the one before it (2)"}},
      {"initial_state_wrong_size.yaml", 4, 34, {"'initial' has 2 values but the block has 1 states"}},
      {"quantizer_interval_not_positive.yaml", 5, 40, {"block 'encoder'", "'interval' must be positive"}},
      {"relational_unknown_operator.yaml", 7, 15, {"block 'too_fast'", "'operator' must be one of <, <=, >, >=, ==, !=", "got '=>'"}},
      {"multiport_switch_without_inputs.yaml", 5, 42, {"block 'pick'", "'inputs' must be between 1 and 1000"}},
      {"transport_delay_negative.yaml", 5, 40, {"block 'late'", "'delay' must be finite and not negative"}},
      {"transport_delay_max_below_delay.yaml", 8, 16, {"block 'late'", "'max_delay' must be finite and at least the delay"}},
      {"dlqr_not_stabilisable.yaml", 4, 3,
       {"block 'controller'", "(A, B) is not stabilisable", "eigenvalue 1.2", "cannot be moved by B"}},
      {"kalman_not_detectable.yaml", 4, 3,
       {"block 'estimator'", "(A, C) is not detectable", "eigenvalue 1.1", "is not seen by the measurement C"}},
      {"kalman_plant_unknown.yaml", 4, 3, {"block 'estimator'", "'plant'", "no block named 'pendulum'"}},
      {"kalman_measurement_delay_negative.yaml", 7, 34, {"block 'estimator'", "'measurement_delay' must be a whole number of samples in 0..100, not -2"}},
      {"kalman_plant_size_mismatch.yaml", 4, 3,
       {"block 'estimator'", "'C' has 3 columns but plant 'plant' has 2 states"}},
      // the plant route at a steady turn (blocks/control/estimator_plant.h)
      {"kalman_turn_without_speed.yaml", 4, 3,
       {"block 'estimator'", "'fix': a turn needs both 'turn_radius' and 'forward_speed'"}},
      {"kalman_turn_of_a_plant_without_turns.yaml", 4, 3,
       {"block 'estimator'", "block 'plant' (state_space) has no steady turns"}},
      {"kalman_turn_with_the_whole_state.yaml", 4, 3,
       {"block 'estimator'", "'C' has 10 columns but the turn model of plant 'bike' has 4 states"}},
      {"kalman_turn_with_an_operating_point.yaml", 4, 3,
       {"block 'estimator'", "'x_op': a turn's operating point is its optimal posture, not given"}},
      {"kalman_turn_with_a_state_fixed.yaml", 4, 3,
       {"block 'estimator'", "'fix': 'lean' cannot be fixed with 'turn_radius' and 'forward_speed'"}},
      {"kalman_turn_backwards.yaml", 4, 3, {"block 'estimator'", "'fix': 'forward_speed' must be positive"}},
      // --- hard stops of the plants ---
      {"tlip_tilt_stops_outside_range.yaml", 4, 35, {"block 'plant'", "'tilt_stops' lies outside the range of theta1"}},
      {"tlip_initial_beyond_stop.yaml", 4, 58,
       {"block 'plant'", "the initial theta2 = 0.7 rad lies beyond 'joint_stops' [-0.5, 0.5]"}},
      {"bicycle_lean_stop_outside_range.yaml", 5, 54, {"block 'bike'", "'lean_stop' must lie within (0, pi/2) rad"}},
      // --- hwio sensor models ---
      {"sensor_noise_density_negative.yaml", 5, 87, {"block 'gyro'", "'noise_density' must not be negative"}},
      {"sensor_bias_drift_negative.yaml", 5, 89, {"block 'encoder'", "'bias_drift' must not be negative"}},
      {"sensor_delay_below_one.yaml", 5, 79, {"block 'gyro'", "'delay' must be a whole number of samples in 1..1000, not 0"}},
      {"sensor_delay_not_whole.yaml", 5, 79, {"block 'gyro'", "'delay' must be an integer"}},
      {"analog_input_bits_out_of_range.yaml", 5, 49, {"block 'adc'", "'bits' must lie in 1..24, not 32"}},
      {"gyro_bias_outside_range.yaml", 5, 78,
       {"block 'gyro'", "'bias' (rad/s) must lie inside the range", "the ADC counts at zero rate are 'zero'"}},
      // --- numbers ---
      {"bad_number.yaml", 4, 22, {"cannot evaluate '2..5'"}},
      {"unknown_unit.yaml", 3, 25, {"'fortnights' is not a known unit"}},
      {"non_finite_value.yaml", 6, 22, {"'1/zero' is not a finite number"}},
      {"undefined_name_in_expression.yaml", 6, 22, {"unknown name 'tua'", "did you mean 'tau'?"}},
      // --- wires ---
      {"wire_without_arrow.yaml", 6, 5, {"a wire is written \"source.port -> destination.port\"", "'u.out => y.in'"}},
      {"wire_with_two_arrows.yaml", 6, 5, {"a wire is written", "'u.out -> y.in -> y.in'"}},
      {"wire_bad_endpoint.yaml", 6, 5, {"cannot read signal 'u.out[one]'", "block.port[i:j]"}},
      {"wire_without_port.yaml", 6, 5, {"signal 'u' needs a port"}},
      {"wire_empty_element_range.yaml", 6, 5, {"empty element range in 'u.out[2:1]'", "j > i"}},
      {"wire_selection_at_destination.yaml", 6, 14, {"destination takes the whole port"}},
      {"wire_unknown_block.yaml", 6, 5, {"no block named 'sourse'", "did you mean 'source'?"}},
      {"wire_unknown_port.yaml", 6, 5, {"block 'u' has no output 'output'", "(its outputs: out)"}},
      {"wire_from_an_input.yaml", 8, 5, {"y.in is an input", "from an output to an input"}},
      {"wire_to_an_output.yaml", 6, 14, {"u.out is an output", "from an output to an input"}},
      {"input_fed_twice.yaml", 8, 14, {"input y.in is fed twice", "malformed/input_fed_twice.yaml:7:5"}},
      {"input_not_fed.yaml", 4, 3, {"input error.in1 is not connected"}},
      {"width_mismatch.yaml", 6, 5, {"width mismatch", "u.out has width 3", "y.in has width 2"}},
      {"element_out_of_range.yaml", 6, 5, {"elements [2:4] are out of range", "u.out has width 3"}},
      {"algebraic_loop.yaml", 4, 3,
       {"algebraic loop: error.out -> k.in -> k.out -> error.in1 -> error.out", "Break it with a unit_delay, or with a block whose output does not depend on its input"}},
      // --- log ---
      {"log_without_port.yaml", 4, 7, {"signal 'u' needs a port"}},
      {"log_unknown_block.yaml", 4, 7, {"no block named 'signl'", "did you mean 'signal'?"}},
      // --- subsystems ---
      {"subsystem_includes_itself.yaml", 5, 34, {"includes itself"}, "parts/recursive_arm.yaml"},
      {"subsystem_file_missing.yaml", 4, 32, {"cannot open", "no_such_arm.yaml"}},
      {"subsystem_without_ports.yaml", 4, 5, {"subsystem 'lag' needs 'ports:"}},
      {"subsystem_unknown_port.yaml", 13, 14, {"block 'lag' has no input 'inptu'", "did you mean 'input'?"}},
      {"subsystem_port_not_fed.yaml", 9, 9, {"subsystem port lag.input is read but nothing feeds it"}},
      // --- simulation settings ---
      {"bad_solver_method.yaml", 6, 20, {"unknown solver method 'rk45'", "did you mean 'rk4'?"}},
      {"t_end_before_t_start.yaml", 6, 10, {"t_end must be later than t_start"}},
      {"unknown_simulation_key.yaml", 5, 3, {"unknown key 't_stop' in simulation", "t_start, t_end, dt_out, solver"}},
      {"negative_tolerance.yaml", 5, 31, {"rtol must be positive"}},
  };
  return faults;
}

std::string malformed_path(const std::string& file) { return source_path("tests/diagrams/malformed/" + file); }

class MalformedDiagram : public ::testing::TestWithParam<Fault> {};

TEST_P(MalformedDiagram, ErrorNamesThePlaceAndTheFault) {
  const Fault& fault = GetParam();
  const std::string path = malformed_path(fault.file);
  try {
    // The hwio registry too: the sensor models' faults are in the catalogue.
    auto compiled = std::make_unique<CompiledDiagram>(build_diagram(load_diagram_file(path), hwio::standard_and_hwio_registry()));
    FAIL() << fault.file << " was accepted";
  } catch (const UserError& error) {
    const std::string expected_file =
        fault.reported_file.empty() ? path
                                    : std::filesystem::path(malformed_path(fault.reported_file)).lexically_normal().string();
    EXPECT_EQ(error.where().file, expected_file);
    EXPECT_EQ(error.where().line, fault.line) << error.what();
    EXPECT_EQ(error.where().column, fault.column) << error.what();
    const std::string prefix =
        expected_file + ":" + std::to_string(fault.line) + ":" + std::to_string(fault.column) + ": error: ";
    EXPECT_EQ(std::string(error.what()).rfind(prefix, 0), 0u) << error.what();
    for (const auto& fragment : fault.fragments)
      EXPECT_NE(error.message().find(fragment), std::string::npos) << "missing '" << fragment << "' in: " << error.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, MalformedDiagram, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<Fault>& fault) {
                           return std::filesystem::path(fault.param.file).stem().string();
                         });

// Every file in the folder has an entry, so a new fault cannot be added without its check.
TEST(MalformedCatalogue, EveryFileIsChecked) {
  std::set<std::string> listed;
  for (const auto& fault : catalogue()) listed.insert(fault.file);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("tests/diagrams/malformed"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_TRUE(listed.count(entry.path().filename().string())) << entry.path() << " has no entry in the catalogue";
  }
  EXPECT_EQ(files, static_cast<int>(listed.size()));
  EXPECT_GE(files, 30);
}

// --set problems have no place in a file: they name the option instead.
std::string set_error(const std::map<std::string, std::string>& overrides) {
  LoadOptions options;
  options.overrides = overrides;
  try {
    compile_file(source_path("diagrams/first_order_lag.yaml"), options);
  } catch (const UserError& error) {
    EXPECT_EQ(error.where().line, 0) << error.what();
    EXPECT_EQ(std::string(error.what()).rfind("error: --set ", 0), 0u) << error.what();
    return error.message();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST(BadSet, UnknownDiagramParameterSuggestsOne) {
  const std::string message = set_error({{"tua", "1"}});
  EXPECT_NE(message.find("--set tua: the diagram has no parameter 'tua' (did you mean 'tau'?)"), std::string::npos)
      << message;
}

TEST(BadSet, UnknownBlockSuggestsOne) {
  EXPECT_NE(set_error({{"rates.k", "2"}}).find("no block 'rates' (did you mean 'rate'?)"), std::string::npos);
}

TEST(BadSet, UnknownBlockParameterSuggestsOne) {
  const std::string message = set_error({{"u.tim", "1"}});
  EXPECT_NE(message.find("--set u.tim: block 'u' of type 'step' has no parameter 'tim' (did you mean 'time'?)"),
            std::string::npos)
      << message;
}

TEST(BadSet, BadValueOfABlockParameter) {
  const std::string message = set_error({{"u.time", "soon"}});
  EXPECT_NE(message.find("--set u.time: cannot evaluate 'soon': unknown name 'soon'"), std::string::npos) << message;
}

TEST(BadSet, BadValueOfADiagramParameter) {
  const std::string message = set_error({{"tau", "3 fortnights"}});
  EXPECT_NE(message.find("--set tau: cannot read '3 fortnights'"), std::string::npos) << message;
}

TEST(BadSet, UnreadableYamlValue) {
  EXPECT_NE(set_error({{"rate.k", "[1, 2"}}).find("--set rate.k: cannot read '[1, 2'"), std::string::npos);
}

}  // namespace
}  // namespace rigflow::testing
