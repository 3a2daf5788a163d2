// rigflow: check, run and analyse block diagrams. See docs/cli.md.
#include <iostream>
#include <vector>

#include "framework/cli/commands.h"
#include "framework/error.h"
#include "git_revision.h"  // generated: RIGFLOW_GIT_REVISION

int main(int argc, char** argv) {
  rigflow::cli::hand_sweep_to_mpi_if_under_mpirun(argc, argv);
  CLI::App app{"rigflow: block-diagram simulation for control engineers"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("rigflow ") + RIGFLOW_VERSION + " (git " + RIGFLOW_GIT_REVISION + ")");
  // Each adder registers one subcommand (the app's newest) and returns what runs it.
  std::vector<std::pair<CLI::App*, rigflow::cli::Action>> actions;
  for (auto adder : {rigflow::cli::add_check_command, rigflow::cli::add_run_command,
                     rigflow::cli::add_blocks_command, rigflow::cli::add_trim_command,
                     rigflow::cli::add_linearize_command, rigflow::cli::add_analyze_command,
                     rigflow::cli::add_sweep_command,
                     rigflow::cli::add_rt_command, rigflow::cli::add_rig_emulator_command, rigflow::cli::add_plot_command,
                     rigflow::cli::add_draw_command, rigflow::cli::add_replay_command, rigflow::cli::add_fit_command,
                     rigflow::cli::add_schema_command, rigflow::cli::add_help_command}) {
    rigflow::cli::Action action = adder(app);
    actions.emplace_back(app.get_subcommands([](CLI::App*) { return true; }).back(), action);
  }
  // The British spelling, which the docs' prose uses too.
  for (const auto& [sub, action] : actions)
    if (sub->get_name() == "linearize") sub->alias("linearise");
  // CLI11 takes an unknown first word for an extra argument and says only that a command is
  // required; name it instead (the main program has no options but --help).
  const auto is_command = [&](const std::string& word) {
    return !app.get_subcommands([&](const CLI::App* sub) { return sub->check_name(word); }).empty();
  };
  if (argc > 1 && argv[1][0] != '-' && !is_command(argv[1])) {
    std::cerr << rigflow::cli::unknown_command_message(app, argv[1]) << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const rigflow::UsageError& e) {
    std::cerr << e.what() << "\nRun with --help for more information.\n";
    return 2;
  } catch (const rigflow::UserError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const rigflow::SimulationError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: internal: " << e.what() << "\n";
    return 3;
  }
  return 2;
}
