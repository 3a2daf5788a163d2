// What the loopback tests (real `rigflow rt` and `rigflow rig-emulator` processes on
// 127.0.0.1) share: reading CSV logs, starting processes, and rig files with ports and
// pseudo-terminal paths of their own, so tests running at the same time never meet.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/csv_table.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {

// Starts `rigflow ARGS` in the background (stdout to `output`, stderr to `output`.err).
inline pid_t spawn_rigflow(const std::vector<std::string>& arguments, const std::string& output) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string binary = RIGFLOW_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = arguments;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!freopen(output.c_str(), "w", stdout) || !freopen((output + ".err").c_str(), "w", stderr)) _exit(126);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// Exit status, or -signal if the process was killed by one.
inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? -WTERMSIG(status) : -1000;
}


// The rig's period in this build and on this machine, from the emulator's own pre-flight
// (issue 21): three times its worst plant step, and the rig file's 1 ms where that fits. Under
// AddressSanitizer at -O1 a bicycle step costs about 0.9-1.1 ms, so the period becomes 3-4 ms.
inline int period_for_this_build(const std::string& rig, const std::string& plant) {
  const CommandResult probe = run_rigflow("rig-emulator --rig " + rig + " --plant " + plant + " --duration 0.05");
  // Accepted: the summary's "(pre-flight worst 412.3 us)"; refused: "... ticks is 1055.68 us".
  std::smatch match;
  const std::string said = probe.out + probe.err;
  if (!std::regex_search(said, match, std::regex("(pre-flight worst|ticks is) ([0-9.]+) us"))) {
    ADD_FAILURE() << "the emulator's pre-flight reported no compute time:\n" << said;
    return 1;
  }
  return std::max(1, static_cast<int>(std::ceil(3 * std::stod(match[2].str()) / 1000)));
}

// The shared test machine stalls for longer than a real rig's time-outs: its virtual CPUs pause
// for about 0.1 s at times (an emulator tick woke 99.7 ms late beside two nice-19 busy loops, and
// rt timed out at 100 ms). A rig file's text with twice that: a 200 ms sensor time-out and a
// 250 ms watchdog (docs/hardening.md). The rig file must have the shipped 10 ms and 50 ms.
inline void widen_time_outs(std::string& rig_text) {
  rig_text.replace(rig_text.find("sensor_timeout: 10 ms"), 21, "sensor_timeout: 200 ms");
  rig_text.replace(rig_text.find("watchdog: 50 ms"), 15, "watchdog: 250 ms");
}

class RigLoopback : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::temp_directory_path() / ("rigflow_rig_" + std::to_string(getpid()));
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }
  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  // A copy of the rig file `relative` (in the source tree) in this test's directory, with UDP
  // ports and the pseudo-terminal path made unique to this process: ctest runs tests of this
  // binary in parallel, and other builds may run theirs on the same machine.
  std::string private_rig(const std::string& relative) {
    std::string text = file_text(source_path(relative));
    const int base = 20000 + static_cast<int>(getpid() % 20000) * 2;
    text = std::regex_replace(text, std::regex(R"(\bport: \d+)"), "port: " + std::to_string(base));
    text = std::regex_replace(text, std::regex(R"(\bhost_port: \d+)"), "host_port: " + std::to_string(base + 1));
    pseudo_terminal_ = path("pty");
    text = std::regex_replace(text, std::regex(R"(device: \S+?([,}]))"), "device: " + pseudo_terminal_ + "$1");
    const std::string copy = path(std::filesystem::path(relative).filename().string());
    std::ofstream(copy) << text;
    return copy;
  }
  const std::string& pseudo_terminal() const { return pseudo_terminal_; }

  // Starts `rigflow rig-emulator` with the pendulum of paper 000 (diagrams/rigs/tlip_plant.yaml)
  // on `rig` for `seconds`, plus `extra` arguments; its output goes to emulator.out(.err) here.
  pid_t start_pendulum_emulator(const std::string& rig, double seconds, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> arguments = {"rig-emulator", "--rig", rig, "--plant",
                                          source_path("diagrams/rigs/tlip_plant.yaml"), "--duration",
                                          std::to_string(seconds)};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return spawn_rigflow(arguments, path("emulator.out"));
  }
  // The pendulum's controller, `rigflow rt diagrams/tlip_momentum.yaml` on `rig` for `seconds`
  // with its log in rt.csv here: run to its end, or started in the background (output to rt.out).
  CommandResult run_pendulum_rt(const std::string& rig, double seconds) {
    return run_rigflow("rt " + source_path("diagrams/tlip_momentum.yaml") + " --rig " + rig + " --duration " +
                       std::to_string(seconds) + " --log " + path("rt.csv"));
  }
  pid_t start_pendulum_rt(const std::string& rig, double seconds, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> arguments = {"rt",         source_path("diagrams/tlip_momentum.yaml"), "--rig", rig,
                                          "--duration", std::to_string(seconds), "--log", path("rt.csv")};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return spawn_rigflow(arguments, path("rt.out"));
  }

  // Starts `rigflow rt DIAGRAM --rig RIG` in the background for `seconds` (log rt.csv, output
  // rt.out here), willing to wait a minute for the rig, and returns once it waits for the rig's
  // first frame. An emulator started after this begins its clock within milliseconds of rt
  // arming, so faults timed on the emulator's clock (`--fault gap=1:0.4`) fall where the test
  // means them, and a short emulator run is not over before rt is ready, however long rt took
  // to start (ASan, a loaded machine).
  pid_t start_rt_first(const std::string& diagram, const std::string& rig, double seconds,
                       const std::vector<std::string>& extra = {}) {
    std::vector<std::string> arguments = {"rt", diagram, "--rig", rig, "--duration", std::to_string(seconds),
                                          "--log", path("rt.csv"), "--connect-timeout", "60"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    std::filesystem::remove(path("rt.out.err"));  // an earlier run's, which would already match
    const pid_t rt = spawn_rigflow(arguments, path("rt.out"));
    EXPECT_TRUE(wait_for_text(path("rt.out.err"), "waiting for the rig", 60)) << file_text(path("rt.out.err"));
    return rt;
  }
  pid_t start_pendulum_rt_first(const std::string& rig, double seconds, const std::vector<std::string>& extra = {}) {
    return start_rt_first(source_path("diagrams/tlip_momentum.yaml"), rig, seconds, extra);
  }
  // `rt DIAGRAM --rig RIG` for `seconds`, started first (start_rt_first), against `rig-emulator
  // --plant PLANT` for `emulator_seconds` with its log in plant.csv here; expects the emulator to
  // end well. rt's exit status and what it printed.
  CommandResult run_against_emulator(const std::string& diagram, const std::string& rig, const std::string& plant,
                                     double seconds, double emulator_seconds,
                                     const std::vector<std::string>& rt_extra = {}) {
    const pid_t rt = start_rt_first(diagram, rig, seconds, rt_extra);
    const pid_t emulator = spawn_rigflow({"rig-emulator", "--rig", rig, "--plant", plant, "--duration",
                                          std::to_string(emulator_seconds), "--log", path("plant.csv")},
                                         path("emulator.out"));
    const CommandResult run = finished_rt(rt);
    EXPECT_EQ(wait_exit(emulator), 0) << file_text(path("emulator.out.err"));
    return run;
  }
  // Waits for an rt started in the background; its exit status and what it printed.
  CommandResult finished_rt(pid_t rt) {
    const int exit_code = wait_exit(rt);
    return {exit_code, file_text(path("rt.out")), file_text(path("rt.out.err"))};
  }
  // Polls `condition` every 10 ms until it holds; false after `seconds`.
  template <class Condition>
  static bool poll_until(Condition condition, double seconds) {
    for (int polls = static_cast<int>(seconds * 100); polls > 0; --polls) {
      if (condition()) return true;
      usleep(10000);
    }
    return false;
  }
  // Waits until `file` contains `text`; false after `seconds`.
  static bool wait_for_text(const std::string& file, const std::string& text, double seconds) {
    return poll_until(
        [&] { return std::filesystem::exists(file) && file_text(file).find(text) != std::string::npos; }, seconds);
  }

  // rt's summary (`rt_output`) reports every row of `log` written and none dropped, and the
  // ticks are consecutive except after an overrun, whose skipped periods show as a gap.
  static void expect_complete_log(const std::string& rt_output, const Csv& log) {
    ASSERT_FALSE(log.rows.empty());
    EXPECT_NE(rt_output.find("log: " + std::to_string(log.rows.size()) + " records written, 0 dropped"),
              std::string::npos)
        << rt_output;
    const int tick = log.column("tick"), overrun = log.column("overrun");
    ASSERT_GE(tick, 0);
    ASSERT_GE(overrun, 0);
    for (std::size_t r = 1; r < log.rows.size(); ++r) {
      if (log.rows[r - 1][overrun] == 0) {
        ASSERT_EQ(log.rows[r][tick], log.rows[r - 1][tick] + 1) << "row " << r;
      }
    }
  }
  // The run went to its end: the last logged tick is `last`, or an overrun in the last rows
  // skipped past it (an overrun skips whole periods, and the loop stops at its duration).
  static void expect_ran_to_tick(const Csv& log, double last) {
    ASSERT_GE(log.rows.size(), 2u);
    const int tick = log.column("tick"), overrun = log.column("overrun");
    const double logged = log.rows.back()[tick];
    const bool overran_at_the_end = log.rows.back()[overrun] != 0 || log.rows.end()[-2][overrun] != 0;
    EXPECT_TRUE(logged == last || (overran_at_the_end && logged < last))
        << "the last tick is " << logged << ", not " << last;
  }
  // The emulated pendulum (its log `plant`) never came near falling while the firmware was
  // armed; returns theta1 at the last armed row (NaN if it never was armed).
  static double expect_pendulum_upright(const Csv& plant) {
    const int theta1 = plant.column("plant.x[0]"), armed = plant.column("firmware.armed");
    EXPECT_GE(theta1, 0);
    EXPECT_GE(armed, 0);
    if (theta1 < 0 || armed < 0) return NAN;
    double last_armed_theta1 = NAN, worst = 0;
    for (const auto& row : plant.rows) {
      if (row[armed] == 0) continue;
      worst = std::max(worst, std::abs(row[theta1]));
      last_armed_theta1 = row[theta1];
    }
    EXPECT_LT(worst, 0.6) << "the pendulum fell";
    return last_armed_theta1;
  }

  std::filesystem::path directory_;
  std::string pseudo_terminal_;
};

}  // namespace rigflow::testing
