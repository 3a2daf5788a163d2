// The rigflow command, run as a user runs it: summaries, result files (CSV and MAT read back
// with matio), --set, exit codes and messages, statistics, JSON and the block reference.
#include <matio.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/csv_table.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

const std::string kLag = source_path("diagrams/first_order_lag.yaml");

std::string temporary(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rigflow_cli_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// Runs the lag diagram with extra arguments and returns its CSV.
Csv run_lag(const std::string& extra, const std::string& name) {
  const std::string out = temporary(name + ".csv");
  const CommandResult result = run_rigflow("run " + kLag + " --out " + out + " " + extra);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, "wrote " + out + "\n");
  Csv csv = read_csv(out);
  std::filesystem::remove(out);
  return csv;
}

// y(t) of the lag tau y' = height u - y, u a unit step at t_step.
double lag(double t, double tau, double t_step, double height) {
  return t < t_step ? 0.0 : height * (1 - std::exp(-(t - t_step) / tau));
}

TEST(Cli, CheckPrintsASummary) {
  const CommandResult result = run_rigflow("check " + kLag);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const std::string& out = result.out;
  EXPECT_NE(out.find(kLag + ": ok"), std::string::npos) << out;
  EXPECT_NE(out.find("diagram:        first_order_lag"), std::string::npos) << out;
  EXPECT_NE(out.find("blocks:         4"), std::string::npos) << out;
  EXPECT_NE(out.find("states:         1 continuous, 0 discrete"), std::string::npos) << out;
  EXPECT_NE(out.find("zero crossings: 1"), std::string::npos) << out;  // the step
  // The integrator has no feedthrough, so it may come before the blocks that feed it; the
  // gain must follow the sum it reads.
  const size_t order = out.find("order:");
  ASSERT_NE(order, std::string::npos);
  EXPECT_LT(out.find(" error", order), out.find(" rate", order));
}

TEST(Cli, CheckJson) {
  const CommandResult result = run_rigflow("check --json " + kLag);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out.rfind("{", 0), 0u);
  EXPECT_NE(result.out.find("\"name\": \"first_order_lag\""), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("\"blocks\": 4"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("\"states\": 1"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("\"zero_crossings\": 1"), std::string::npos) << result.out;
}

// diagrams/two_rate_controller.yaml samples every 0.01 s from t = 0 and controls every 0.05 s
// from t = 0.025 s (its sensor_period, control_period and control_offset): check shows the
// offset of the second rate, in the summary and in the JSON.
TEST(Cli, CheckListsRatesWithTheirOffsets) {
  const std::string two_rate = source_path("diagrams/two_rate_controller.yaml");
  const CommandResult text = run_rigflow("check " + two_rate);
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("rates:          continuous, 0.01 s, 0.05 s (offset 0.025 s)\n"), std::string::npos)
      << text.out;
  const CommandResult json = run_rigflow("check --json " + two_rate);
  EXPECT_EQ(json.exit_code, 0) << json.err;
  EXPECT_NE(json.out.find("\"rate_offsets\": [0, 0.025"), std::string::npos) << json.out;  // %.17g: 0.025000000000000001
}

// The pendulum's block declares its state [rad, rad/s, rad, rad/s] and its energy in joules
// (blocks/plants/tlip.cc); check lists them. The lag's signals carry bare numbers: no units.
TEST(Cli, CheckListsTheUnitsOfSignals) {
  const CommandResult pendulum = run_rigflow("check " + source_path("diagrams/tlip_momentum.yaml"));
  EXPECT_EQ(pendulum.exit_code, 0) << pendulum.err;
  EXPECT_NE(pendulum.out.find("\n  units:\n"), std::string::npos) << pendulum.out;
  EXPECT_NE(pendulum.out.find("\n    plant.x: rad, rad/s, rad, rad/s\n"), std::string::npos) << pendulum.out;
  EXPECT_NE(pendulum.out.find("\n    plant.energy: N*m\n"), std::string::npos) << pendulum.out;
  const CommandResult lag = run_rigflow("check " + kLag);
  EXPECT_EQ(lag.out.find("units:"), std::string::npos) << lag.out;
}

TEST(Cli, RunWritesCsvWithHeaderAndAnalyticValues) {
  const Csv csv = run_lag("", "plain");
  EXPECT_EQ(csv.header, (std::vector<std::string>{"t", "u.out[0]", "y.out[0]"}));
  ASSERT_EQ(csv.rows.size(), 501u);  // t_end 5 s every 0.01 s, both ends
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), 3u);
    EXPECT_NEAR(row[2], lag(row[0], 0.5, 0.1, 1.0), 1e-6) << "t = " << row[0];
  }
  EXPECT_EQ(csv.rows.front()[0], 0.0);
  EXPECT_DOUBLE_EQ(csv.rows.back()[0], 5.0);
}

TEST(Cli, SetDiagramParameterChangesTheResult) {
  const Csv csv = run_lag("--set tau=0.25 --set t_step=1", "set_parameter");
  ASSERT_EQ(csv.rows.size(), 501u);
  for (const auto& row : csv.rows) EXPECT_NEAR(row[2], lag(row[0], 0.25, 1.0, 1.0), 1e-6) << "t = " << row[0];
}

TEST(Cli, SetBlockParameterChangesTheResult) {
  const Csv csv = run_lag("--set u.after=2.5 --set rate.k=4", "set_block");  // k = 1/tau
  ASSERT_EQ(csv.rows.size(), 501u);
  for (const auto& row : csv.rows) {
    if (std::abs(row[0] - 0.1) > 1e-9) {
      EXPECT_EQ(row[1], row[0] < 0.1 ? 0.0 : 2.5) << "t = " << row[0];
    }
    EXPECT_NEAR(row[2], lag(row[0], 0.25, 0.1, 2.5), 2.5e-6) << "t = " << row[0];
  }
}

TEST(Cli, OptionsOverrideTheSimulationSection) {
  const Csv csv = run_lag("--t-end 2 --dt-out 0.5", "options");
  ASSERT_EQ(csv.rows.size(), 5u);
  EXPECT_DOUBLE_EQ(csv.rows.back()[0], 2.0);
}

// Reads a double matrix variable out of a MAT file (column-major), with its dimensions.
std::vector<double> read_mat_variable(mat_t* file, const char* name, size_t* rows, size_t* cols) {
  matvar_t* var = Mat_VarRead(file, name);
  if (!var) return {};
  std::vector<double> values;
  if (var->class_type == MAT_C_DOUBLE && var->rank == 2) {
    *rows = var->dims[0];
    *cols = var->dims[1];
    const double* data = static_cast<const double*>(var->data);
    values.assign(data, data + *rows * *cols);
  }
  Mat_VarFree(var);
  return values;
}

TEST(Cli, MatFileReadsBackLikeTheCsv) {
  const std::string mat = temporary("results.mat");
  const CommandResult result = run_rigflow("run " + kLag + " --out " + mat);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv csv = run_lag("", "for_mat");
  mat_t* file = Mat_Open(mat.c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(file, nullptr);
  size_t rows = 0, cols = 0;
  const std::vector<double> t = read_mat_variable(file, "t", &rows, &cols);
  ASSERT_EQ(rows, csv.rows.size());
  ASSERT_EQ(cols, 1u);
  const std::vector<double> signals = read_mat_variable(file, "signals", &rows, &cols);
  ASSERT_EQ(rows, csv.rows.size());
  ASSERT_EQ(cols, 2u);
  size_t y_rows = 0, y_cols = 0;
  const std::vector<double> y = read_mat_variable(file, "y_out_0", &y_rows, &y_cols);
  ASSERT_EQ(y_rows, csv.rows.size());
  for (size_t r = 0; r < rows; ++r) {
    EXPECT_EQ(t[r], csv.rows[r][0]);
    EXPECT_EQ(signals[r], csv.rows[r][1]);         // column 0: u.out[0]
    EXPECT_EQ(signals[rows + r], csv.rows[r][2]);  // column 1: y.out[0]
    EXPECT_EQ(y[r], csv.rows[r][2]);
  }
  // The labels travel with the data.
  matvar_t* labels = Mat_VarRead(file, "labels");
  ASSERT_NE(labels, nullptr);
  ASSERT_EQ(labels->class_type, MAT_C_CELL);
  matvar_t* second = Mat_VarGetCell(labels, 1);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(std::string(static_cast<const char*>(second->data), second->dims[1]), "y.out[0]");
  Mat_VarFree(labels);
  Mat_Close(file);
  std::filesystem::remove(mat);
}

TEST(Cli, BadDiagramExitsOneWithAPlacedMessage) {
  const std::string bad = source_path("tests/diagrams/malformed/unknown_block_type.yaml");
  const CommandResult check = run_rigflow("check " + bad);
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_EQ(check.out, "");
  EXPECT_EQ(check.err, bad + ":4:13: error: unknown block type 'integrater' (did you mean 'integrator'?)\n");
  const CommandResult run = run_rigflow("run " + bad + " --out " + temporary("never.csv"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err, check.err);
  EXPECT_FALSE(std::filesystem::exists(temporary("never.csv")));
}

// docs/yaml.md, "Errors": the example file's four mistakes, in one run of check and of run.
// (Their positions are worked out independently in tests/framework/loader_errors_test.cc; this
// keeps the page true.)
TEST(Cli, TheYamlDocsErrorsExampleIsWhatCheckAndRunPrint) {
  std::ifstream doc(source_path("docs/yaml.md"));
  std::stringstream whole;
  whole << doc.rdbuf();
  const std::string text = whole.str();
  const size_t section = text.find("\n## Errors\n");
  ASSERT_NE(section, std::string::npos);
  const auto block_after = [&](const std::string& opening, size_t from) {
    const size_t begin = text.find(opening, from);
    const size_t end = text.find("```\n", begin + opening.size());
    EXPECT_NE(begin, std::string::npos);
    return std::make_pair(text.substr(begin + opening.size(), end - begin - opening.size()), end);
  };
  const auto [yaml, yaml_end] = block_after("```yaml\n", section);
  const auto [expected, expected_end] = block_after("```\n$ rigflow check first.yaml\n", yaml_end);
  const std::string file = temporary("first.yaml");
  std::ofstream(file) << yaml;
  for (const std::string& command : {"check " + file, "run " + file + " --out " + temporary("never.csv")}) {
    const CommandResult result = run_rigflow(command);
    EXPECT_EQ(result.exit_code, 1) << command;
    std::string shown = result.err;
    for (size_t at = shown.find(file); at != std::string::npos; at = shown.find(file, at))
      shown.replace(at, file.size(), "first.yaml");
    EXPECT_EQ(shown, expected) << command;
  }
  std::filesystem::remove(file);
}

TEST(Cli, MissingFileAndBadSetExitOne) {
  const CommandResult missing = run_rigflow("check /nonexistent/diagram.yaml");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("/nonexistent/diagram.yaml: error: cannot open"), std::string::npos) << missing.err;
  const CommandResult bad_set = run_rigflow("run " + kLag + " --set tua=1 --out " + temporary("never.csv"));
  EXPECT_EQ(bad_set.exit_code, 1);
  EXPECT_EQ(bad_set.err, "error: --set tua: the diagram has no parameter 'tua' (did you mean 'tau'?)\n");
  const CommandResult no_equals = run_rigflow("run " + kLag + " --set tau --out " + temporary("never.csv"));
  EXPECT_EQ(no_equals.exit_code, 1);
  EXPECT_NE(no_equals.err.find("--set tau: expected BLOCK.PARAM=VALUE or PARAMETER=VALUE"), std::string::npos);
}

TEST(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(run_rigflow("").exit_code, 2);                       // no subcommand
  EXPECT_EQ(run_rigflow("frobnicate").exit_code, 2);             // unknown subcommand
  EXPECT_EQ(run_rigflow("check").exit_code, 2);                  // missing FILE
  EXPECT_EQ(run_rigflow("run " + kLag + " --solver rk45").exit_code, 2);
  EXPECT_EQ(run_rigflow("run " + kLag + " --rtol -1").exit_code, 2);
  EXPECT_EQ(run_rigflow("check " + kLag + " --no-such-flag").exit_code, 2);
  const CommandResult help = run_rigflow("run --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--set"), std::string::npos);
}

TEST(Cli, StatsCountTheStepEvent) {
  const std::string out = temporary("stats.csv");
  const CommandResult result = run_rigflow("run " + kLag + " --stats --out " + out);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("solver statistics:"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("events:               1\n"), std::string::npos) << result.out;  // the step at 0.1 s
  EXPECT_NE(result.out.find("steps:"), std::string::npos);
  std::filesystem::remove(out);
}

TEST(Cli, RunJson) {
  const std::string out = temporary("json.csv");
  const CommandResult result = run_rigflow("run " + kLag + " --json --out " + out);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out.rfind("{\"results\": \"" + out + "\", \"statistics\": {", 0), 0u) << result.out;
  EXPECT_NE(result.out.find("\"events\": 1,"), std::string::npos) << result.out;
  int open = 0, close = 0;
  for (char c : result.out) open += c == '{', close += c == '}';
  EXPECT_EQ(open, close) << result.out;
  std::filesystem::remove(out);
}

TEST(Cli, BlocksMarkdownListsEveryRegisteredType) {
  const CommandResult result = run_rigflow("blocks --markdown");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out.rfind("# Block reference\n", 0), 0u);
  const BlockRegistry& registry = standard_registry();
  for (const auto& type : registry.types())
    EXPECT_NE(result.out.find("## `" + type + "` (" + registry.doc(type).category + ")"), std::string::npos) << type;
  EXPECT_NE(result.out.find("| `restitution` | number | dimensionless | 1 |"), std::string::npos);
  EXPECT_NE(result.out.find("| `time` | number (s) | time (s) | 1 |"), std::string::npos);  // step's
  const CommandResult text = run_rigflow("blocks");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("second_order_integrator (continuous)"), std::string::npos);
}

}  // namespace
}  // namespace rigflow::testing
