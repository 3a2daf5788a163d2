// Numeric faults stop the run with a message naming where they happened: a NaN or infinity in
// a signal (block, port, time), a CVODE failure (flag, time, the states to blame); the rows
// written before the failure stay on disk.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

std::string simulation_error(const std::string& yaml) {
  try {
    simulate_text(yaml);
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

// 1/(t - 1) is infinite only at t = 1, a sample hit of the hold but not an output row
// (rows at 0, 0.3, ..., 1.2): found there, not later as the held value.
TEST(NumericFaults, InfinityAtASampleHitNamesTheBlockPortAndTime) {
  for (const char* method : {"bdf", "rk4"}) {
    const std::string message = simulation_error(std::string(R"y(
rigflow: 1
blocks:
  time: {type: clock}
  f: {type: expression, inputs: [u], formula: "1/(u - 1)"}
  hold: {type: zero_order_hold, period: 0.5}
wires: [time.out -> f.u, f.out -> hold.in]
log: [time.out]
simulation: {t_end: 2, dt_out: 0.3, solver: {step: 0.25, method: )y") + method + "}}\n");
    EXPECT_NE(message.find("signal f.out[0] became inf at t = 1"), std::string::npos) << method << ": " << message;
  }
}

// The zero crossing of `u - 0.5` fires at t = 0.5, where 1/(u - 0.5) is infinite.
TEST(NumericFaults, InfinityAtAnEventIsFoundThere) {
  const std::string message = simulation_error(R"y(
rigflow: 1
blocks:
  u: {type: ramp, slope: 1}
  g: {type: step, time: 0.5}
  f: {type: expression, inputs: [u, g], formula: "g/(u - 0.5)"}
wires: [u.out -> f.u, g.out -> f.g]
log: [u.out]
simulation: {t_end: 2, dt_out: 0.3}
)y");
  EXPECT_NE(message.find("signal f.out[0] became inf at t = 0.5"), std::string::npos) << message;
}

// x' = x^2, x(0) = 1 escapes to infinity at t = 1: CVODE gives up just before, naming x,
// not the quiet state beside it.
TEST(NumericFaults, DivergenceNamesTheFlagTimeAndState) {
  const std::string message = simulation_error(R"y(
rigflow: 1
blocks:
  one: {type: constant, value: 1}
  quiet: {type: integrator, x0: 0}
  square: {type: expression, inputs: [x], formula: "x*x"}
  x: {type: integrator, x0: 1}
wires: [one.out -> quiet.in, x.out -> square.x, square.out -> x.in]
log: [x.out, quiet.out]
simulation: {t_end: 2, dt_out: 0.1}
)y");
  EXPECT_NE(message.find("CVode failed with CV_"), std::string::npos) << message;
  EXPECT_NE(message.find(" at t = 0.99"), std::string::npos) << message;
  EXPECT_NE(message.find("states to blame (fastest relative to tolerance): x.x0 = "), std::string::npos) << message;
}

// A stiff system (time constant 1e-6 s) with a non-stiff method and few steps allowed.
TEST(NumericFaults, TooMuchWorkNamesTheStiffState) {
  const std::string message = simulation_error(R"y(
rigflow: 1
blocks:
  u: {type: sine, frequency: 1}
  calm: {type: integrator, x0: 0}
  plant: {type: state_space, A: [[-1e6]], B: [[1e6]], C: [[1]], D: [[0]]}
wires: [u.out -> plant.in, u.out -> calm.in]
log: [plant.out]
simulation: {t_end: 1, dt_out: 0.1, solver: {method: adams, max_steps: 50}}
)y");
  EXPECT_NE(message.find("CVode failed with CV_TOO_MUCH_WORK at t = "), std::string::npos) << message;
  EXPECT_NE(message.find("states to blame (largest weighted local error): plant.x0 = "), std::string::npos) << message;
}

// sqrt(1 - t) is NaN after t = 1: rows 0, 0.1, ..., 1 are on disk, the error names f.out.
TEST(NumericFaults, CsvKeepsTheRowsUpToTheFailure) {
  const auto dir = std::filesystem::temp_directory_path() / ("rigflow_faults_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "nan.yaml") << R"y(
rigflow: 1
blocks:
  time: {type: clock}
  f: {type: expression, inputs: [u], formula: "sqrt(1 - u)"}
wires: [time.out -> f.u]
log: [f.out]
simulation: {t_end: 2, dt_out: 0.1}
)y";
  const std::string csv = (dir / "nan.csv").string();
  const CommandResult result = run_rigflow("run " + (dir / "nan.yaml").string() + " --out " + csv);
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("signal f.out[0] became nan at t = 1.1"), std::string::npos) << result.err;
  std::ifstream in(csv);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 12u);  // the header and t = 0, 0.1, ..., 1
  EXPECT_EQ(lines[0], "t,f.out[0]");
  EXPECT_EQ(lines[11].substr(0, 2), "1,");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rigflow::testing
