// rigflow replay: a loopback rig run (emulator + rt on 127.0.0.1), then the controller re-run
// offline on the logged sensor values. The test checks every command of every tick itself
// against the log (through replay --out), not only replay's own verdict.
#include <cmath>
#include <cstring>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "tests/hwio/loopback_support.h"

namespace rigflow::testing {
namespace {

bool bitwise_equal(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

TEST_F(RigLoopback, ReplayReproducesEveryCommandAndReportsTheFirstDifference) {
  const std::string rig = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
  const std::string diagram = source_path("diagrams/tlip_momentum.yaml");
  const pid_t rt_pid = start_pendulum_rt_first(rig, 2);
  const pid_t emulator = start_pendulum_emulator(rig, 3.5);
  const CommandResult rt = finished_rt(rt_pid);
  wait_exit(emulator);
  ASSERT_EQ(rt.exit_code, 0) << rt.err;
  const Csv log = read_csv(path("rt.csv"));
  ASSERT_GT(log.rows.size(), 1000u);
  const int command = log.column("rig.command.plant.V[0]"), tick = log.column("tick");
  ASSERT_GE(command, 0);

  // 1. The same diagram: every command reproduced bit for bit.
  CommandResult replay = run_rigflow("replay " + diagram + " --log " + path("rt.csv") + " --out " + path("replay.csv"));
  ASSERT_EQ(replay.exit_code, 0) << replay.err << replay.out;
  EXPECT_NE(replay.out.find(std::to_string(log.rows.size()) + " ticks of"), std::string::npos) << replay.out;
  EXPECT_NE(replay.out.find("reproduced bit for bit"), std::string::npos) << replay.out;
  const Csv replayed = read_csv(path("replay.csv"));
  ASSERT_EQ(replayed.rows.size(), log.rows.size());
  const int replayed_command = replayed.column("replay.command.plant.V[0]");
  ASSERT_GE(replayed_command, 0);
  std::set<double> distinct_commands;
  for (std::size_t r = 0; r < log.rows.size(); ++r) {
    ASSERT_EQ(replayed.rows[r][0], log.rows[r][tick]);
    ASSERT_TRUE(bitwise_equal(replayed.rows[r][replayed_command], log.rows[r][command]))
        << "tick " << log.rows[r][tick] << ": " << replayed.rows[r][replayed_command] << " vs " << log.rows[r][command];
    distinct_commands.insert(log.rows[r][command]);
  }
  // The comparison is not vacuous: the controller's command kept changing during the run. (How
  // far it swings depends on how the emulated pendulum's start meets rt's arming, so the
  // count of different values is asserted, not a range: under ASan one run swung 0.09 V.)
  EXPECT_GT(distinct_commands.size(), log.rows.size() / 2) << "of " << log.rows.size() << " ticks";

  // 2. A changed gain (R = 1.05 instead of 1): replay names the first tick that differs; the
  // test finds that tick itself in the changed replay's output.
  std::string text = file_text(diagram);
  text = std::regex_replace(text, std::regex(R"(\n    R: 1\n)"), "\n    R: 1.05\n");
  ASSERT_NE(text.find("R: 1.05"), std::string::npos);
  std::ofstream(path("changed.yaml")) << text;
  CommandResult changed = run_rigflow("replay " + path("changed.yaml") + " --log " + path("rt.csv") + " --out " +
                                      path("changed.csv"));
  EXPECT_EQ(changed.exit_code, 1) << changed.out;
  const Csv changed_run = read_csv(path("changed.csv"));
  ASSERT_EQ(changed_run.rows.size(), log.rows.size());
  std::size_t first = 0;
  while (first < log.rows.size() && bitwise_equal(changed_run.rows[first][replayed_command], log.rows[first][command])) ++first;
  ASSERT_LT(first, log.rows.size()) << "a changed gain changed no command";
  const std::string expected = "differs from the log at tick " + std::to_string(static_cast<long>(log.rows[first][tick])) +
                               " (t = ";
  EXPECT_NE(changed.err.find(expected), std::string::npos) << changed.err;
  EXPECT_NE(changed.err.find("rig.command.plant.V[0]"), std::string::npos) << changed.err;

  // 3. A log missing a record (not an overrun gap) cannot be replayed past it: a placed error.
  // The row removed is the first from tick 500 on that is one period after the row before it
  // and not an overrun itself (an overrun there would make the hole a legitimate gap). It is
  // chosen from the rows read above; the file's lines are copied as they are, less that one.
  const int overrun = log.column("overrun");
  ASSERT_GE(overrun, 0);
  std::size_t removed_row = 0;
  for (std::size_t r = 1; r < log.rows.size() && removed_row == 0; ++r) {
    const std::vector<double>& here = log.rows[r];
    const std::vector<double>& before = log.rows[r - 1];
    if (here[tick] >= 500 && here[tick] == before[tick] + 1 && here[overrun] == 0 && before[overrun] == 0) removed_row = r;
  }
  ASSERT_GT(removed_row, 0u);
  const long removed_tick = std::lround(log.rows[removed_row][tick]);
  std::vector<std::string> lines;
  std::ifstream in(path("rt.csv"));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GT(lines.size(), log.rows.size());
  // 1-based line number: the lines before the first row (header, comments), then the row.
  const int removed_line = static_cast<int>(lines.size() - log.rows.size() + removed_row + 1);
  std::ofstream holed(path("holed.csv"));
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (static_cast<int>(i + 1) != removed_line) holed << lines[i] << "\n";
  holed.close();
  CommandResult hole = run_rigflow("replay " + diagram + " --log " + path("holed.csv"));
  EXPECT_EQ(hole.exit_code, 1);
  EXPECT_NE(hole.err.find("holed.csv:" + std::to_string(removed_line) + ":1: error: ticks " + std::to_string(removed_tick) + " .. " +
                             std::to_string(removed_tick) + " are missing"),
            std::string::npos)
      << hole.err;

  // 4. Not a log of rigflow rt: a clear error.
  std::ofstream(path("plain.csv")) << "tick,t\n0,0\n";
  CommandResult plain = run_rigflow("replay " + diagram + " --log " + path("plain.csv"));
  EXPECT_EQ(plain.exit_code, 1);
  EXPECT_NE(plain.err.find("plain.csv:1:1: error: the log has no '# rigflow-rt-log:' line"), std::string::npos) << plain.err;
}

}  // namespace
}  // namespace rigflow::testing
