// The `rigflow` command: each subcommand registers its options on a CLI11 app and returns a
// function that runs it. Exit codes: 0 success, 1 a problem in the user's files, 2 bad usage.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace rigflow::cli {

using Action = std::function<int()>;

Action add_check_command(CLI::App& app);
Action add_run_command(CLI::App& app);
Action add_blocks_command(CLI::App& app);
Action add_trim_command(CLI::App& app);       // trim_command.cc
Action add_linearize_command(CLI::App& app);  // linearize_command.cc
Action add_analyze_command(CLI::App& app);  // paper 000 analysis (analyze_command.cc)
Action add_sweep_command(CLI::App& app);
Action add_rt_command(CLI::App& app);            // real time against a rig (rt_command.cc)
Action add_rig_emulator_command(CLI::App& app);  // rig_emulator_command.cc
Action add_plot_command(CLI::App& app);  // result files drawn as PNG/SVG (plot_command.cc)
Action add_replay_command(CLI::App& app);  // a rt log re-run offline (replay_command.cc)
Action add_fit_command(CLI::App& app);  // parameter estimation from logs (fit_command.cc)
Action add_draw_command(CLI::App& app);  // diagram pictures (draw_command.cc)
Action add_schema_command(CLI::App& app);  // JSON Schemas for editors (schema_command.cc)
Action add_help_command(CLI::App& app);  // a command's help, docs/cli.md (help_command.cc)

// docs/cli.md: every command of `app` and its options, as Markdown.
std::string cli_markdown(const CLI::App& app);
// "error: unknown command 'rnu' (did you mean 'run'?)" or, with no close match, the list of commands.
std::string unknown_command_message(const CLI::App& app, const std::string& word);
// Under mpirun, `rigflow sweep` becomes rigflow-mpi (beside this binary); elsewhere a no-op.
void hand_sweep_to_mpi_if_under_mpirun(int argc, char** argv);

// `--set BLOCK.PARAM=VALUE` / `PARAMETER=VALUE` options as loader overrides (run_command.cc).
std::map<std::string, std::string> parse_sets(const std::vector<std::string>& sets);
// `--overlay FILE` (repeatable): YAML files of BLOCK.PARAM: VALUE, applied like --set (framework/overlay.h).
void add_overlay_option(CLI::App* command, std::vector<std::string>& overlays);

// Prints a value as JSON (numbers with full precision).
std::string json_number(double value);
std::string json_string(const std::string& text);

}  // namespace rigflow::cli
