#include "tests/support/block_fixtures.h"

#include <memory>
#include <sstream>

#include "tests/support/test_support.h"

namespace rigflow::testing {

// Types not listed here are built from their documented defaults.
const std::vector<Fixture>& fixtures() {
  static const std::vector<Fixture> list = {
      {"constant", "constant", "value: [1, 2]"},
      {"step", "step", "time: 0.3, before: -1, after: 2"},
      // Periods short enough that the run crosses several edges and wraps.
      {"pulse", "pulse", "period: 0.05, width: 0.02, delay: 0.01"},
      {"square", "square", "frequency: 20"},
      {"derivative_discrete", "derivative", "period: 0.01", 2},
      // A horizon of a few steps, so that recording also drops entries.
      {"transport_delay", "transport_delay", "delay: 0.03, max_delay: 0.05, buffer_size: 16", 2},
      {"noise", "noise", "power: [0.1, 0.2], period: 0.01, seed: 3"},
      {"repeating_sequence", "repeating_sequence", "times: [0, 0.03, 0.07], values: [0, 1, -1]"},
      // Sample times within the run (0 to 2 s), and past its last one.
      {"from_file", "from_file", "file: " + source_path("tests/blocks/sources/data/samples.csv")},
      {"from_file_nearest", "from_file",
       "file: " + source_path("tests/blocks/sources/data/samples.csv") + ", interpolation: nearest, outside: zero"},
      {"gain_scalar", "gain", "k: 2.5", 3},
      {"gain_matrix", "gain", "k: [[1, 2], [3, 4], [5, 6]]"},
      {"sum", "sum", "signs: \"+-+\"", 2},
      {"integrator", "integrator", "x0: [0, 0.01]"},
      // The drive swings the state into both limits within the run.
      {"integrator_limited", "integrator", "x0: [0, 0.01], lower: -0.02, upper: 0.03"},
      {"saturation", "saturation", "lower: -0.5, upper: 0.4", 2},
      {"dead_zone", "dead_zone", "start: -0.2, end: 0.3", 2},
      {"lookup_table_1d", "lookup_table", "breakpoints: [-0.2, 0, 0.3], table: [1, -1, 2]", 2},
      {"lookup_table_2d", "lookup_table",
       "row_breakpoints: [-0.2, 0.3], column_breakpoints: [-0.1, 0, 0.2], table: [[1, 2, 3], [4, 5, 6]], "
       "interpolation: nearest"},
      {"relay", "relay", "on_point: 0.1, off_point: -0.1, on_value: 2, off_value: -2", 2},
      // The drives swing faster than these limits and wider than this band within the run.
      {"rate_limiter", "rate_limiter", "rising: 0.5, falling: -0.8, time_constant: 0.01", 2},
      {"backlash", "backlash", "width: 0.2, time_constant: 0.01", 2},
      {"friction", "friction", "coulomb: 0.1, static: 0.15, viscous: 0.05"},
      {"selector", "selector", "indices: [2, 0]", 3},
      // The drives (amplitude 0.3 about 0.05) cross these thresholds and levels within the run.
      {"quantizer", "quantizer", "interval: 0.1, mode: floor", 2},
      {"min_max", "min_max", "function: max", 3},
      {"min_max_inputs", "min_max", "function: min, inputs: 3", 2},
      {"sign", "sign", "", 2},
      {"relational", "relational", "operator: \"<=\"", 2},
      {"relational_threshold", "relational", "operator: \">\", threshold: 0.1", 2},
      {"logic", "logic", "operator: xor, inputs: 3", 2},
      {"switch", "switch", "criterion: \">\", threshold: 0.1", 2},
      {"multiport_switch", "multiport_switch", "inputs: 3", 2},
      {"expression", "expression", "inputs: [x, v], formula: \"-2*x - 0.5*v + sin(x)\""},
      {"state_space", "state_space", "A: [[0, 1], [-4, -0.5]], B: [[0], [1]], C: [[1, 0]], D: [[0.1]]"},
      {"transfer_function", "transfer_function", "num: [1, 3], den: [1, 2, 5]"},
      {"discrete_state_space", "discrete_state_space",
       "A: [[0.9, 0.1], [0, 0.8]], B: [[0], [1]], C: [[1, 1]], D: [[0.5]], period: 0.02"},
      {"unit_delay", "unit_delay", "x0: [0, 0], period: 0.02"},
      {"low_pass", "low_pass", "cutoff: 5, order: 3"},
      {"low_pass_discrete", "low_pass", "cutoff: 5, order: 4, period: 0.01"},
      {"high_pass", "high_pass", "cutoff: 2, order: 2, period: 0.01"},
      {"notch", "notch", "frequency: 3, quality: 4"},
      {"discrete_transfer_function", "discrete_transfer_function", "num: [0.5, 0.2], den: [1, -0.6, 0.1], period: 0.02"},
      {"discrete_transfer_function_sos", "discrete_transfer_function",
       "sos: [[1, 2, 1, 1, -0.5, 0.2], [1, 0, -1, 1, 0.1, 0.3]], period: 0.02"},
      {"zero_order_hold", "zero_order_hold", "period: 0.05, offset: 0.01", 2},
      {"lqr", "lqr", "A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [[1, 0], [0, 1]], R: [[1]]"},
      {"dlqr", "dlqr", "period: 0.05, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [[1, 0], [0, 1]], R: [[1]], "
       "N: [[0.1], [0]]"},
      {"luenberger_observer", "luenberger_observer",
       "A: [[0, 1], [-2, -3]], B: [[0], [1]], C: [[1, 0]], D: [[0.1]], poles: [[-4, 1]]"},
      {"luenberger_observer_discrete", "luenberger_observer",
       "period: 0.02, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0]], L: [[0.5], [2]]"},
      {"kalman_filter", "kalman_filter",
       "period: 0.02, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0]], D: [[0.1]], Qn: [1e-3, 1e-2], Rn: 0.1"},
      {"kalman_filter_time_varying", "kalman_filter",
       "period: 0.02, Ad: [[1, 0.02, 0], [0, 1, 0.02], [0, 0, 0.9]], Bd: [[0], [0], [0.02]], "
       "C: [[1, 0, 0], [0, 0, 1]], Qn: [1e-3, 1e-2, 1e-2], Rn: [0.1, 0.2], N: [[0.001, 0], [0, 0], [0, 0.001]], "
       "gain: time_varying, P0: [1, 1, 1]"},
      // The plant route: the model and gains are workspace parameters set by the design stage.
      {"kalman_filter_plant", "kalman_filter", "period: 0.02, plant: plant, C: [[1, 0]], Qn: [1e-3, 1e-2], Rn: 0.1, u_op: [0]", 1,
       "  plant: {type: state_space, A: [[0, 1], [-2, -1]], B: [[0], [1]], C: [[1, 0]]}\n  zero: {type: constant, value: 0}\n",
       "  - zero.out -> plant.in\n"},
      {"kalman_filter_plant_time_varying", "kalman_filter",
       "period: 0.02, plant: plant, C: [[1, 0]], Qn: [1e-3, 1e-2], Rn: 0.1, u_op: [0], gain: time_varying, P0: [1, 1]", 1,
       "  plant: {type: state_space, A: [[0, 1], [-2, -1]], B: [[0], [1]], C: [[1, 0]]}\n  zero: {type: constant, value: 0}\n",
       "  - zero.out -> plant.in\n"},
      {"luenberger_observer_plant", "luenberger_observer", "plant: plant, C: [[1, 0]], poles: [-3, -4], u_op: [0.1]", 1,
       "  plant: {type: state_space, A: [[0, 1], [-2, -1]], B: [[0], [1]], C: [[1, 0]]}\n  zero: {type: constant, value: 0}\n",
       "  - zero.out -> plant.in\n"},
      {"lookup_table_vector", "lookup_table", "breakpoints: [-0.2, 0, 0.3], table: [[1, 2], [-1, 0], [2, 5]]"},
      {"lookup_table_rows_from", "lookup_table", "breakpoints: [-0.2, 0.3], rows_from: [k1, k2], width: 2", 1,
       "  x: {type: constant, value: [0, 0]}\n"
       "  k1: {type: lqr, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [1, 0], R: 1}\n"
       "  k2: {type: lqr, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [4, 0], R: 1}\n",
       "  - x.out -> k1.x\n  - x.out -> k2.x\n"},
      {"variable_state_feedback", "variable_state_feedback", "x0: [0.1, 0]", 4},
      {"product", "product", "ops: \"*/\"", 2},
      {"bumpless_transfer", "bumpless_transfer", "time_constant: 0.1"},
      {"pid_limited", "pid", "Kp: 2, Ki: 5, Kd: 0.1, lower: -0.2, upper: 0.3, anti_windup: clamping, tracking: true"},
      {"pid_discrete", "pid",
       "Kp: 2, Ki: 5, Kd: 0.1, period: 0.01, integrator_method: tustin, filter_method: backward_euler, lower: -0.2, "
       "upper: 0.3, anti_windup: back_calculation"},
      {"scope", "scope", "file: allocation.png"},
      {"switch_supervisor", "switch_supervisor",
       "inputs: {y: [a, b]}, expressions: {e: \"a*a + b\"}, modes: [calm, busy], "
       "transitions: [{from: calm, to: busy, guard: \"e > 0.1\", hysteresis: 0.01}, "
       "{from: busy, to: calm, guard: \"e < 0.05 or t > 1.5\"}], "
       "commands: {calm: u_calm, busy: u_busy}, dwell: 0.05"},
      // Away from rest, so that every term of the pendulum's own Jacobian is alive.
      {"tlip", "tlip", "B: 0.002, initial: [0.3, -0.7, -0.4, 1.1]"},
      {"bicycle_turn_lqr", "bicycle_turn_lqr", "plant: bike, speed: 5, design: straight", 1,
       "  bike: {type: bicycle_whipple}\n  zero: {type: constant, value: 0}\n",
       "  - zero.out -> bike.lean_torque\n  - zero.out -> bike.steer_torque\n  - zero.out -> bike.drive_torque\n"},
  };
  return list;
}

std::vector<Fixture> all_fixtures(const BlockRegistry& registry) {
  std::vector<Fixture> result = fixtures();
  for (const std::string& type : registry.types()) {
    bool listed = false;
    for (const Fixture& f : fixtures()) listed = listed || f.type == type;
    if (!listed) result.push_back({type + "_defaults", type, ""});
  }
  return result;
}

std::string block_text(const Fixture& f) {
  return "{type: " + f.type + (f.parameters.empty() ? "" : ", " + f.parameters) + "}";
}

std::string diagram_text(const Fixture& f, const BlockRegistry& registry, const std::string& name_prefix) {
  const YAML::Node node = YAML::Load(block_text(f));
  const Scope scope;
  const BlockParameters parameters(node, "allocation_test", scope, registry.doc(f.type), "dut");
  const std::unique_ptr<Block> probe = registry.factory(f.type)(parameters);
  std::ostringstream yaml;
  yaml << "rigflow: 1\nname: " << name_prefix << f.label << "\nblocks:\n  dut: " << block_text(f) << "\n"
       << f.extra_blocks;
  std::ostringstream wires;
  wires << f.extra_wires;
  for (size_t i = 0; i < probe->inputs().size(); ++i) {
    const PortDeclaration& port = probe->inputs()[i];
    const int width = port.width == kInheritedWidth ? f.inherited_width : port.width;
    yaml << "  drive" << i << ": {type: sine, amplitude: 0.3, frequency: " << 0.7 + 0.13 * static_cast<double>(i)
         << ", bias: 0.05}\n";
    if (width == 1) {
      wires << "  - drive" << i << ".out -> dut." << port.name << "\n";
      continue;
    }
    yaml << "  spread" << i << ": {type: gain, k: [";
    for (int w = 0; w < width; ++w) yaml << (w ? ", " : "") << "[" << 1.0 - 0.3 * w << "]";
    yaml << "]}\n";
    wires << "  - drive" << i << ".out -> spread" << i << ".in\n";
    wires << "  - spread" << i << ".out -> dut." << port.name << "\n";
  }
  yaml << "wires:" << (wires.str().empty() ? " []\n" : "\n" + wires.str());
  return yaml.str();
}

}  // namespace rigflow::testing
