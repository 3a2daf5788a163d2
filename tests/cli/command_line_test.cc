// The command line itself: an unknown command is named, with the closest command or the list
// of commands, and exits 2 (bad usage); `rigflow help` explains a command.
#include <sstream>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// The commands `rigflow --help` lists (CLI11's own formatter, not rigflow's reference).
std::vector<std::string> listed_commands() {
  const CommandResult help = run_rigflow("--help");
  EXPECT_EQ(help.exit_code, 0);
  std::istringstream lines(help.out);
  std::vector<std::string> names;
  bool in_list = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("Subcommands:", 0) == 0) in_list = true;
    else if (in_list && line.rfind("  ", 0) == 0 && line[2] != ' ')  // "  linearize, linearise   Linearise ..."
      names.push_back(line.substr(2, line.find_first_of(", ", 2) - 2));
    else if (in_list && !line.empty()) in_list = false;
  }
  return names;
}

// Issue 20: the version with the git revision, the British alias, help for a command.
TEST(CommandLine, VersionAliasAndHelpAnswer) {
  const CommandResult version = run_rigflow("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("rigflow 0.", 0), 0u) << version.out;
  EXPECT_NE(version.out.find("(git "), std::string::npos) << version.out;
  const CommandResult alias = run_rigflow("linearise " + source_path("diagrams/tlip_momentum.yaml") + " --block plant");
  EXPECT_EQ(alias.exit_code, 0) << alias.err;
  EXPECT_EQ(alias.out, run_rigflow("linearize " + source_path("diagrams/tlip_momentum.yaml") + " --block plant").out);
  const CommandResult help = run_rigflow("help linearise");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("Usage: "), std::string::npos);
  EXPECT_NE(help.out.find("--block"), std::string::npos) << help.out;
  EXPECT_EQ(run_rigflow("help").exit_code, 0);
  const CommandResult run_help = run_rigflow("help run");
  EXPECT_EQ(run_help.exit_code, 0);
  EXPECT_NE(run_help.out.find("--out"), std::string::npos) << run_help.out;
}

TEST(CommandLine, AMisspeltCommandIsNamedWithTheClosest) {
  const CommandResult result = run_rigflow("rnu x.yaml");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(result.err, "error: unknown command 'rnu' (did you mean 'run'?)\nRun with --help for more information.\n");
  EXPECT_NE(run_rigflow("chekc x.yaml").err.find("error: unknown command 'chekc' (did you mean 'check'?)"),
            std::string::npos);
}

// "qqzx" is four edits from every command (plot, trim, rt, fit, ...), too far for a guess: then
// every command is listed.
TEST(CommandLine, AnUnknownCommandFarFromAllListsThem) {
  const CommandResult result = run_rigflow("qqzx x.yaml");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err.rfind("error: unknown command 'qqzx' (the commands are ", 0), 0) << result.err;
  const std::vector<std::string> commands = listed_commands();
  EXPECT_GE(commands.size(), 12u);
  for (const auto& name : commands)
    EXPECT_TRUE(result.err.find(" " + name + ",") != std::string::npos ||
                result.err.find(" " + name + ")") != std::string::npos)
        << name << " missing from: " << result.err;
}

TEST(CommandLine, HelpExplainsACommand) {
  const CommandResult run = run_rigflow("help run");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, run_rigflow("run --help").out);
  EXPECT_NE(run.out.find("--solver"), std::string::npos);
  const CommandResult all = run_rigflow("help");
  EXPECT_EQ(all.exit_code, 0);
  EXPECT_NE(all.out.find("Subcommands:"), std::string::npos) << all.out;
  const CommandResult unknown = run_rigflow("help rnu");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("error: unknown command 'rnu' (did you mean 'run'?)"), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace rigflow::testing
