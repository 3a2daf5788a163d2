#include "tests/support/test_support.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "hwio/register.h"

namespace rigflow::testing {

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

std::string source_path(const std::string& relative) { return std::string(RIGFLOW_SOURCE_DIR) + "/" + relative; }

std::unique_ptr<CompiledDiagram> compile_text(const std::string& yaml, const std::string& file) {
  LoadOptions load;
  load.errors_to_build = true;  // as rigflow check and run do
  return std::make_unique<CompiledDiagram>(build_diagram(load_diagram_text(yaml, file, load), standard_registry()));
}

std::unique_ptr<CompiledDiagram> compile_file(const std::string& path, const LoadOptions& options) {
  return std::make_unique<CompiledDiagram>(build_diagram(load_diagram_file(path, options), standard_registry()));
}

std::unique_ptr<CompiledDiagram> compile_file_with_hwio(const std::string& path, const LoadOptions& options) {
  return std::make_unique<CompiledDiagram>(
      build_diagram(load_diagram_file(path, options), hwio::standard_and_hwio_registry()));
}

SimulationRun simulate_with_events(const CompiledDiagram& compiled) {
  Simulator simulator(compiled, compiled.diagram().simulation);
  SimulationRun run;
  simulator.run(run.table);
  run.events = simulator.event_times();
  return run;
}

ResultTable simulate(const CompiledDiagram& compiled) { return simulate_with_events(compiled).table; }

void expect_events_near(const std::vector<double>& events, const std::vector<double>& expected, double tolerance) {
  std::string located;
  for (double t : events) located += " " + std::to_string(t);
  ASSERT_EQ(events.size(), expected.size()) << "the located events:" << located;
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(events[i], expected[i], tolerance) << "event " << i;
}

ResultTable simulate_text(const std::string& yaml) { return simulate(*compile_text(yaml)); }

std::string load_error(const std::string& yaml, const std::string& file) {
  try {
    compile_text(yaml, file);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> load_error_lines(const std::string& yaml, const std::string& file) {
  return split_lines(load_error(yaml, file));
}

std::vector<std::vector<double>> read_reference_csv(const std::string& relative) {
  std::ifstream in(source_path(relative));
  EXPECT_TRUE(in.good()) << "cannot read " << relative;
  std::vector<std::vector<double>> rows;
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

Eigen::MatrixXd reference_matrix(const std::vector<double>& row) {
  EXPECT_GE(row.size(), 2u) << "a reference matrix row starts with rows, cols";
  if (row.size() < 2) return {};
  const auto rows = static_cast<Eigen::Index>(row[0]), cols = static_cast<Eigen::Index>(row[1]);
  EXPECT_EQ(row.size(), static_cast<size_t>(2 + rows * cols)) << "a " << rows << "x" << cols << " reference matrix";
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, cols);
  for (Eigen::Index i = 0; i < rows * cols && static_cast<size_t>(2 + i) < row.size(); ++i)
    m(i / cols, i % cols) = row[static_cast<size_t>(2 + i)];
  return m;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

CommandResult run_rigflow(const std::string& arguments) {
  static int counter = 0;
  const std::string base = (std::filesystem::temp_directory_path() /
                            ("rigflow_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++)))
                               .string();
  const std::string command =
      std::string(RIGFLOW_BINARY) + " " + arguments + " >" + base + ".out 2>" + base + ".err </dev/null";
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = file_text(base + ".out");
  result.err = file_text(base + ".err");
  std::filesystem::remove(base + ".out");
  std::filesystem::remove(base + ".err");
  return result;
}

const StateFeedbackDesign& state_feedback(const Diagram& diagram, const std::string& name) {
  const int b = diagram.block_index(name);
  if (b < 0) throw std::invalid_argument("no block '" + name + "'");
  const auto* design = dynamic_cast<const StateFeedbackDesign*>(diagram.design(b));
  if (!design) throw std::invalid_argument("block '" + name + "' has no state-feedback design");
  return *design;
}

}  // namespace rigflow::testing
