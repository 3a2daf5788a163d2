// Issue 19, part 1: every command accepts every block type `rigflow blocks` lists. One diagram
// holds a block of each group (hwio included) and check, run, linearize, trim, analyze, draw and
// sweep all take it. The groups come from `rigflow blocks --markdown`, so a new group fails the
// test until it has a block here.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "tests/support/sanitizers.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace every_command_test {

// A block of each group, wired into one loop: ref -> controller -> lag -> motor -> encoder ->
// controller, with the other blocks hanging off the motor's angle.
const std::map<std::string, std::string> kBlockOfGroup = {
    {"sources", "  ref: {type: step, time: 0.01}\n"},
    {"control", "  controller: {type: pid, Kp: 2, Ki: 0.5}\n"},
    {"filters", "  lag: {type: low_pass, cutoff: 20 Hz, order: 1}\n"},
    {"continuous", "  motor: {type: integrator}\n"},
    {"hwio", "  encoder: {type: encoder_input, counts_per_revolution: 4096, period: 1 ms}\n"},
    {"discrete", "  held: {type: unit_delay, period: 1 ms}\n"},
    {"logic", "  far: {type: relational, operator: '>', threshold: 0.5}\n"},
    {"routing", "  route: {type: switch, threshold: 0.5}\n"},
    {"actuators", "  prop: {type: propeller_thrust}\n"},
    {"math", "  off: {type: gain, k: 0}\n"},
    {"plants", "  pendulum: {type: tlip}\n"},
    {"sinks", "  view: {type: scope, file: every_group.png}\n"},
};

const char* kWires =
    "wires:\n"
    "  - ref.out -> controller.r\n"
    "  - encoder.out -> controller.y\n"
    "  - controller.u -> lag.in\n"
    "  - lag.out -> motor.in\n"
    "  - motor.out -> encoder.angle\n"
    "  - motor.out -> held.in\n"
    "  - motor.out -> far.in\n"
    "  - motor.out -> route.in1\n"
    "  - far.out -> route.control\n"
    "  - held.out -> route.in2\n"
    "  - route.out -> prop.command\n"
    "  - ref.out -> off.in\n"
    "  - off.out -> pendulum.V\n"
    "  - motor.out -> view.in0\n"
    "simulation: {t_end: 0.05}\n";

// The groups of `rigflow blocks --markdown`: its "## `type` (group)" headings.
std::set<std::string> listed_groups() {
  const CommandResult blocks = run_rigflow("blocks --markdown");
  EXPECT_EQ(blocks.exit_code, 0) << blocks.err;
  std::set<std::string> groups;
  static const std::regex heading(R"(^## `[a-z_0-9]+` \(([a-z_]+)\)$)", std::regex::multiline);
  for (auto it = std::sregex_iterator(blocks.out.begin(), blocks.out.end(), heading); it != std::sregex_iterator();
       ++it)
    groups.insert((*it)[1].str());
  return groups;
}

TEST(EveryCommand, TheDiagramHoldsABlockOfEveryGroupThatBlocksLists) {
  std::set<std::string> here;
  for (const auto& [group, block] : kBlockOfGroup) here.insert(group);
  const std::set<std::string> listed = listed_groups();
  EXPECT_GT(listed.size(), 5u);
  EXPECT_EQ(here, listed);
}

TEST(EveryCommand, CheckRunLinearizeTrimAnalyzeDrawAndSweepAcceptEveryGroup) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "every_command";
  std::filesystem::create_directories(dir);
  const std::string diagram = (dir / "every_group.yaml").string();
  {
    std::ofstream out(diagram);
    out << "rigflow: 1\nname: every_group\nblocks:\n";
    for (const auto& [group, block] : kBlockOfGroup) out << block;
    out << kWires;
  }
  {
    std::ofstream(dir / "every_group_sweep.yaml")
        << "rigflow_sweep: 1\ndiagram: every_group.yaml\nt_end: 0.02 s\n"
           "variables:\n  kp: {grid: {from: 1, to: 2, count: 2}}\n"
           "set:\n  controller.Kp: kp\nmetrics:\n  peak: {max_abs: motor.out}\n";
  }
  const std::string commands[] = {
      "check " + diagram,
      "run " + diagram + " --out " + (dir / "every_group.csv").string(),
      "linearize " + diagram + " --input lag.out --output motor.out",
      "trim " + diagram + " --block lag --fix in=0",
      "analyze " + diagram,
      "draw " + diagram + " -o " + (dir / "every_group.svg").string(),
      "sweep " + (dir / "every_group_sweep.yaml").string() + " --out " + (dir / "every_group_sweep.csv").string(),
  };
  for (const std::string& command : commands) {
    const CommandResult result = run_rigflow(command);
    EXPECT_EQ(result.exit_code, 0) << command << "\n" << result.err;
    EXPECT_EQ(result.err.find("unknown block type"), std::string::npos) << command << "\n" << result.err;
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "every_group.png"));  // the scope drew at the end of the run
}

// Under mpirun the sweep is run by rigflow-mpi, a binary of its own (framework/cli/mpi): it must
// take the same block types. Skipped where the build found no MPI.
TEST(EveryCommand, TheMpiSweepAcceptsEveryGroup) {
  const std::filesystem::path mpi_binary = std::filesystem::path(RIGFLOW_BINARY).parent_path() / "rigflow-mpi";
  if (!std::filesystem::exists(mpi_binary)) GTEST_SKIP() << "no rigflow-mpi in this build";
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "every_command_mpi";
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "every_group.yaml");
    out << "rigflow: 1\nname: every_group\nblocks:\n";
    for (const auto& [group, block] : kBlockOfGroup) out << block;
    out << kWires;
  }
  std::ofstream(dir / "every_group_sweep.yaml")
      << "rigflow_sweep: 1\ndiagram: every_group.yaml\nt_end: 0.02 s\n"
         "variables:\n  kp: {grid: {from: 1, to: 2, count: 2}}\n"
         "set:\n  controller.Kp: kp\nmetrics:\n  peak: {max_abs: motor.out}\n";
  const std::string log = (dir / "mpi.log").string();
#if RIGFLOW_UNDER_ASAN
  const std::string no_leak_check = "ASAN_OPTIONS=detect_leaks=0 ";  // OpenMPI's own (sweep_cli_test.cc)
#else
  const std::string no_leak_check;
#endif
  const std::string command =
      no_leak_check +
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
      "mpirun --oversubscribe -np 2 " + std::string(RIGFLOW_BINARY) + " sweep " +
      (dir / "every_group_sweep.yaml").string() + " --out " + (dir / "mpi.csv").string() + " > " + log + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << file_text(log);
  EXPECT_EQ(file_text(log).find("unknown block type"), std::string::npos) << file_text(log);
}

}  // namespace every_command_test
}  // namespace rigflow::testing
