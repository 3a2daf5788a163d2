// Helpers shared by the test suites: load diagrams from text, simulate them, capture errors,
// run the rigflow command.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "blocks/standard_blocks.h"
#include "framework/compiled_diagram.h"
#include "framework/loader.h"
#include "framework/simulator.h"

namespace rigflow::testing {

// An Eigen vector from a list: vec({1.0, 2.0}).
Eigen::VectorXd vec(std::initializer_list<double> values);

// Path of a file in the source tree, e.g. source_path("diagrams/first_order_lag.yaml").
std::string source_path(const std::string& relative);
// The whole text of a file (empty if it cannot be read).
std::string file_text(const std::string& path);
// The numbers of a reference CSV under the source tree (`relative`): lines starting with '#' and
// the one header line skipped, one vector per row. Fails the test if the file cannot be read.
std::vector<std::vector<double>> read_reference_csv(const std::string& relative);
// A matrix written as one reference row: rows, cols, then the entries row by row (as the SciPy
// generators under tests/framework/control/reference write them).
Eigen::MatrixXd reference_matrix(const std::vector<double>& row);

std::unique_ptr<CompiledDiagram> compile_text(const std::string& yaml, const std::string& file = "test.yaml");
std::unique_ptr<CompiledDiagram> compile_file(const std::string& path, const LoadOptions& options = {});
// The same for a diagram with hwio blocks (sensor and actuator models): the standard and the hwio registry.
std::unique_ptr<CompiledDiagram> compile_file_with_hwio(const std::string& path, const LoadOptions& options = {});
// The design stage's StateFeedbackDesign of block `name` (an lqr, bicycle_turn_lqr); fails the
// test (throws) if it has none.
const StateFeedbackDesign& state_feedback(const Diagram& diagram, const std::string& name);

// Simulates with the diagram's own simulation settings.
ResultTable simulate(const CompiledDiagram& compiled);
ResultTable simulate_text(const std::string& yaml);

// A simulation's logged table and the times of the events the solver located.
struct SimulationRun {
  ResultTable table;
  std::vector<double> events;
};
SimulationRun simulate_with_events(const CompiledDiagram& compiled);
// Expects exactly one located event per expected time, each within `tolerance` of it.
void expect_events_near(const std::vector<double>& events, const std::vector<double>& expected, double tolerance);

// The message of the UserError that loading/building/compiling `yaml` throws ("" if none).
std::string load_error(const std::string& yaml, const std::string& file = "test.yaml");
// The same, a line each (a file's mistakes come together, one per line).
std::vector<std::string> split_lines(const std::string& text);
std::vector<std::string> load_error_lines(const std::string& yaml, const std::string& file = "test.yaml");

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
// Runs the rigflow binary with `arguments` (a shell-quoted string), capturing both streams.
CommandResult run_rigflow(const std::string& arguments);

}  // namespace rigflow::testing
