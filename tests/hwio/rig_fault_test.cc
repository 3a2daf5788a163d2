// Faults on a loopback rig (emulator + rt, real processes on 127.0.0.1), each detected,
// counted and handled as docs/rig.md says: duplicated and dropped sensor frames are counted
// and the run goes on; a cut link is a sensor time-out (exit 1, the log complete up to the
// tick that found it, which is within a period of the time-out) and, on the rig, the
// firmware watchdog sets the motor safe; a host killed mid-run leaves the firmware watchdog
// to set the motor safe, after which the rig only sends heartbeats.
// (Killed emulator, corrupted frames, gaps and a stuck gyro: rig_loopback_test.cc.)
#include <algorithm>
#include <cmath>
#include <regex>
#include <string>

#include "tests/hwio/loopback_support.h"

namespace rigflow::testing {
namespace {

constexpr double kPeriod = 1e-3, kWatchdog = 0.250, kSensorTimeout = 0.200;  // tlip_udp_test.yaml

// The number before `label` in `text` ("... 12 duplicated ..."), or -1.
long count_before(const std::string& text, const std::string& label) {
  std::smatch match;
  if (!std::regex_search(text, match, std::regex("(\\d+) " + label))) return -1;
  return std::stol(match[1]);
}

// Checks that the firmware set the motor safe by its watchdog, one watchdog time after the
// last command it received and not earlier, and returns that tick's time. The last command
// arrived in the last tick whose command count grew; the watchdog runs on the wall clock, and
// a tick's work lies between its wake-up (t + lateness) and t + lateness + compute, so the
// bound holds however late either tick was (under ASan the host's last command before a cut
// came 3 ms early on the emulator's tick clock).
double expect_set_safe_by_watchdog(const Csv& plant, double after, double* last_command_at) {
  const int t = plant.column("t"), applied = plant.column("firmware.applied.plant.V[0]"),
            trips = plant.column("firmware.watchdog_trips"), commands = plant.column("firmware.commands"),
            lateness = plant.column("lateness"), compute = plant.column("compute");
  if (std::min({t, applied, trips, commands, lateness, compute}) < 0) {
    ADD_FAILURE() << "a column is missing from plant.csv";
    return -1;
  }
  const std::vector<double>* last_command = nullptr;
  const std::vector<double>* set_safe = nullptr;
  for (std::size_t i = 1; i < plant.rows.size(); ++i)
    if (plant.rows[i][commands] > plant.rows[i - 1][commands]) last_command = &plant.rows[i];
  for (const auto& row : plant.rows)
    if (last_command && !set_safe && row[t] > std::max(after, (*last_command)[t]) && row[applied] == 0) set_safe = &row;
  if (!last_command || !set_safe) {
    ADD_FAILURE() << (last_command ? "the motor was never set safe" : "no command was ever received");
    return -1;
  }
  *last_command_at = (*last_command)[t];
  const double latest_trip = (*set_safe)[t] + (*set_safe)[lateness] + (*set_safe)[compute],
               earliest_command = (*last_command)[t] + (*last_command)[lateness];
  EXPECT_GE(latest_trip - earliest_command, kWatchdog - 1e-6);  // 1e-6: the log's rounding
  EXPECT_EQ(plant.rows.back()[trips], 1);
  EXPECT_EQ(plant.rows.back()[applied], 0);
  return (*set_safe)[t];
}

class RigFaults : public RigLoopback {
 protected:
  // Runs the emulator with `faults` and rt for `seconds`; returns rt's result. rt starts first,
  // so the faults' times on the emulator's clock are times after rt armed.
  CommandResult run(const std::string& faults, double seconds, double emulator_seconds) {
    rig_ = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
    const pid_t rt_pid = start_pendulum_rt_first(rig_, seconds);
    const pid_t emulator =
        start_pendulum_emulator(rig_, emulator_seconds, {"--log", path("plant.csv"), "--fault", faults});
    CommandResult rt = finished_rt(rt_pid);
    emulator_exit_ = wait_exit(emulator);
    return rt;
  }
  void expect_balanced() { expect_pendulum_upright(read_csv(path("plant.csv"))); }
  std::string rig_;
  int emulator_exit_ = -1;
};

TEST_F(RigFaults, DuplicatedSensorFramesAreIgnoredAndCounted) {
  const CommandResult rt = run("duplicate=0.2,seed=5", 2, 3.5);
  ASSERT_EQ(rt.exit_code, 0) << rt.err;
  EXPECT_EQ(emulator_exit_, 0);
  const Csv log = read_csv(path("rt.csv"));
  expect_complete_log(rt.out, log);
  const double frames = log.rows.back()[log.column("rig.frames")];
  const long duplicates = count_before(rt.out, "duplicated or late");
  // About a fifth of the frames came twice; each second copy was recognised and not used.
  EXPECT_GT(duplicates, 0.12 * frames) << rt.out;
  EXPECT_LT(duplicates, 0.28 * frames) << rt.out;
  EXPECT_LE(duplicates, count_before(file_text(path("emulator.out")), "duplicated"));
  EXPECT_EQ(log.rows.back()[log.column("rig.lost")], 0);
  expect_balanced();
}

TEST_F(RigFaults, DroppedSensorFramesAreCountedAsLostAndTheRunGoesOn) {
  const CommandResult rt = run("drop=0.1,seed=9", 2, 3.5);
  ASSERT_EQ(rt.exit_code, 0) << rt.err;
  const Csv log = read_csv(path("rt.csv"));
  expect_complete_log(rt.out, log);
  const double frames = log.rows.back()[log.column("rig.frames")], lost = log.rows.back()[log.column("rig.lost")];
  EXPECT_GT(lost, 0.06 * (frames + lost));
  EXPECT_LT(lost, 0.14 * (frames + lost));
  expect_balanced();
}

TEST_F(RigFaults, ACutLinkIsASensorTimeOutAndTheFirmwareWatchdogSetsTheMotorSafe) {
  const double cut = 1.5;  // emulator time
  const CommandResult rt = run("cut=" + std::to_string(cut), 5, 3);
  EXPECT_EQ(rt.exit_code, 1) << rt.err;
  EXPECT_NE(rt.err.find("error: sensor time-out"), std::string::npos) << rt.err;
  EXPECT_NE(rt.err.find("actuators set to their safe values"), std::string::npos) << rt.err;
  const Csv log = read_csv(path("rt.csv"));
  expect_complete_log(rt.out, log);
  // The last row is the tick that found the time-out (its inputs lost); the row before it was
  // still within the time-out: the time-out was found within one period of expiring.
  ASSERT_GE(log.rows.size(), 2u);
  const int age = log.column("rig.sensor_age"), ok = log.column("rig.inputs_ok");
  EXPECT_EQ(log.rows.back()[ok], 0);
  EXPECT_GT(log.rows.back()[age], kSensorTimeout);
  EXPECT_EQ(log.rows[log.rows.size() - 2][ok], 1);
  EXPECT_LT(log.rows[log.rows.size() - 2][age], kSensorTimeout + 2 * kPeriod);
  // The rig heard nothing after the cut (not even the host's safe commands): its watchdog set
  // the motor safe one watchdog time after the last command, which came before the cut.
  const Csv plant = read_csv(path("plant.csv"));
  double last_command = -1;
  const double off_at = expect_set_safe_by_watchdog(plant, cut, &last_command);
  ASSERT_GT(off_at, 0);
  EXPECT_LE(last_command, cut + kPeriod) << "a command got through the cut";
  EXPECT_LT(off_at - cut, kWatchdog + 0.03);  // two periods, and slack for a loaded test machine
}

TEST_F(RigFaults, AHostKilledMidRunLeavesTheFirmwareWatchdogToSetTheMotorSafe) {
  rig_ = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
  const pid_t rt = start_pendulum_rt_first(rig_, 10);
  const pid_t emulator = start_pendulum_emulator(rig_, 6, {"--log", path("plant.csv")});
  // Killed once its loop has run for a while (its log has grown past ~1000 rows), at most
  // after 4 s: a loaded machine may take long to start it.
  for (int i = 0; i < 400; ++i) {
    std::error_code error;
    if (std::filesystem::file_size(path("rt.csv"), error) > 300000 && !error) break;
    usleep(10000);
  }
  kill(rt, SIGKILL);
  EXPECT_EQ(wait_exit(rt), -SIGKILL);
  EXPECT_EQ(wait_exit(emulator), 0) << file_text(path("emulator.out.err"));
  const Csv plant = read_csv(path("plant.csv"));
  ASSERT_FALSE(plant.rows.empty());
  double last_command = -1;
  const double off_at = expect_set_safe_by_watchdog(plant, 0, &last_command);
  ASSERT_GT(off_at, 0);
  EXPECT_GT(last_command, 0.5);
  EXPECT_LT(off_at - last_command, kWatchdog + 0.03);
  EXPECT_EQ(plant.rows.back()[plant.column("firmware.armed")], 0);
  // Without a host, the rig sends heartbeats only.
  EXPECT_GT(count_before(file_text(path("emulator.out")), "heartbeats sent"), 10) << file_text(path("emulator.out"));
}

// A rig file that leaves a signal the controller reads unmeasured, or a command unsent, is
// refused before anything is sent, naming the signal.
TEST_F(RigLoopback, RigFileMustMeasureWhatTheControllerReadsAndSendWhatItComputes) {
  std::string text = file_text(source_path("tests/hwio/rigs/tlip_udp_test.yaml"));
  const std::string gyro_line = "  - {channel: 3, port: \"plant.x[3]\", scale: 1e-6}\n";
  ASSERT_NE(text.find(gyro_line), std::string::npos);
  std::string unmeasured = text;
  unmeasured.erase(unmeasured.find(gyro_line), gyro_line.size());
  std::ofstream(path("unmeasured.yaml")) << unmeasured;
  CommandResult rt = run_rigflow("rt " + source_path("diagrams/tlip_momentum.yaml") + " --rig " + path("unmeasured.yaml"));
  EXPECT_EQ(rt.exit_code, 1);
  EXPECT_NE(rt.err.find("unmeasured.yaml: error: measured.in3 reads plant.x[3], which the hardware replaces, but no "
                        "sensor channel measures it"),
            std::string::npos)
      << rt.err;
  std::string unsent = text;
  const auto actuators = unsent.find("actuators:");
  unsent.erase(actuators, unsent.find("watchdog:") - actuators);
  std::ofstream(path("unsent.yaml")) << unsent;
  rt = run_rigflow("rt " + source_path("diagrams/tlip_momentum.yaml") + " --rig " + path("unsent.yaml"));
  EXPECT_EQ(rt.exit_code, 1);
  EXPECT_NE(rt.err.find("controller.u drives plant.V[0], which the hardware replaces, but no actuator channel sends it"),
            std::string::npos)
      << rt.err;
}

}  // namespace
}  // namespace rigflow::testing
