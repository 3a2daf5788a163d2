// Hardware in the loop on 127.0.0.1: the rig emulator (plant of paper 000 from Table 2's first
// row) against `rigflow rt diagrams/tlip_momentum.yaml`, both real processes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/hwio/loopback_support.h"

namespace rigflow::testing {
namespace {

// More than half of the 5001 ticks of a 5 s run are computed; the rest are periods skipped
// after overruns, which the log accounts for (expect_complete_log). How many are skipped depends
// on the machine's load: 3956 rows in one normal `ctest -j2` run, 2958 to 4850 in six
// sanitized runs of the serial test on the 2-core machine.
constexpr size_t kMostTicks = 2500;

TEST_F(RigLoopback, UdpPendulumStaysBalancedAndEveryTickIsLogged) {
  const std::string rig = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
  const pid_t rt_pid = start_pendulum_rt_first(rig, 5);
  const pid_t emulator = start_pendulum_emulator(rig, 6.5, {"--log", path("plant.csv")});
  const CommandResult rt = finished_rt(rt_pid);
  const int emulator_exit = wait_exit(emulator);
  ASSERT_EQ(rt.exit_code, 0) << rt.err << rt.out;
  EXPECT_EQ(emulator_exit, 0) << file_text(path("emulator.out.err"));
  // Statistics are printed.
  EXPECT_NE(rt.out.find("wake-up lateness: p50"), std::string::npos) << rt.out;
  EXPECT_NE(rt.out.find("compute per tick"), std::string::npos) << rt.out;
  const Csv log = read_csv(path("rt.csv"));
  ASSERT_GT(log.rows.size(), kMostTicks);
  expect_complete_log(rt.out, log);
  expect_ran_to_tick(log, 5000);
  // The emulated pendulum stays balanced while the controller runs: theta1 heads back to the
  // trim 0.135607 rad of the paper and never comes near falling over.
  EXPECT_NEAR(expect_pendulum_upright(read_csv(path("plant.csv"))), 0.135607, 0.05);
}

TEST_F(RigLoopback, SerialPendulumStaysBalancedAndEveryTickIsLogged) {
  const std::string rig = private_rig("tests/hwio/rigs/tlip_serial_test.yaml");
  const pid_t emulator =
      start_pendulum_emulator(rig, 6.5, {"--log", path("plant.csv"), "--pty", pseudo_terminal()});
  // The emulator creates the device the host opens (so rt cannot start first here).
  ASSERT_TRUE(poll_until([&] { return std::filesystem::exists(pseudo_terminal()); }, 30))
      << file_text(path("emulator.out.err"));
  CommandResult rt = run_pendulum_rt(rig, 5);
  const int emulator_exit = wait_exit(emulator);
  ASSERT_EQ(rt.exit_code, 0) << rt.err << rt.out;
  EXPECT_EQ(emulator_exit, 0) << file_text(path("emulator.out.err"));
  const Csv log = read_csv(path("rt.csv"));
  ASSERT_GT(log.rows.size(), kMostTicks);
  expect_complete_log(rt.out, log);
  expect_ran_to_tick(log, 5000);
  EXPECT_EQ(log.rows.back()[log.column("rig.crc_errors")], 0);
  EXPECT_NEAR(expect_pendulum_upright(read_csv(path("plant.csv"))), 0.135607, 0.05);
}

TEST_F(RigLoopback, KilledEmulatorIsASensorTimeOutWithACompleteLog) {
  const std::string rig = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
  const pid_t emulator = start_pendulum_emulator(rig, 10);
  const pid_t killer = fork();
  if (killer == 0) {
    // Once rt's loop has run a while (its log past ~1000 rows; at most 5 s: a loaded machine
    // may take long to start it), not at a fixed time that could come before rt connects.
    for (int i = 0; i < 500; ++i) {
      std::error_code error;
      if (std::filesystem::file_size(path("rt.csv"), error) > 300000 && !error) break;
      usleep(10000);
    }
    kill(emulator, SIGKILL);
    _exit(0);
  }
  CommandResult rt = run_pendulum_rt(rig, 5);
  wait_exit(killer);
  wait_exit(emulator);
  EXPECT_EQ(rt.exit_code, 1) << rt.err;
  EXPECT_NE(rt.err.find("sensor time-out"), std::string::npos) << rt.err;
  const Csv log = read_csv(path("rt.csv"));
  expect_complete_log(rt.out, log);
  // The last logged tick is the one that detected the time-out: about 200 ms after the kill.
  const double last = log.rows.back()[log.column("t")];
  EXPECT_GT(last, 0.5);
  EXPECT_LT(last, 4.0);
  EXPECT_GT(log.rows.back()[log.column("rig.sensor_age")], 0.2);  // the rig's sensor_timeout
}

TEST_F(RigLoopback, CorruptedFramesAreCountedAndRejected) {
  const std::string rig = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
  const pid_t rt_pid = start_pendulum_rt_first(rig, 2);
  const pid_t emulator = start_pendulum_emulator(rig, 3.5, {"--fault", "corrupt=0.05,seed=3"});
  const CommandResult rt = finished_rt(rt_pid);
  wait_exit(emulator);
  ASSERT_EQ(rt.exit_code, 0) << rt.err;
  const Csv log = read_csv(path("rt.csv"));
  ASSERT_FALSE(log.rows.empty());
  const double crc_errors = log.rows.back()[log.column("rig.crc_errors")];
  const double frames = log.rows.back()[log.column("rig.frames")];
  // About 5 % of the frames were corrupted; every one was caught by the CRC.
  EXPECT_GT(crc_errors, 0.02 * frames);
  EXPECT_LT(crc_errors, 0.10 * frames);
  const std::string emulator_out = file_text(path("emulator.out"));
  EXPECT_NE(emulator_out.find("corrupted"), std::string::npos);
}

TEST_F(RigLoopback, SigtermDisarmsFlushesTheLogAndExitsZero) {
  const std::string rig = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
  const pid_t rt = start_pendulum_rt_first(rig, 20);
  const pid_t emulator = start_pendulum_emulator(rig, 4, {"--log", path("plant.csv")});
  // The signal comes a second after rt armed, into a running loop with rows in its log.
  EXPECT_TRUE(wait_for_text(path("rt.out.err"), "rt: armed", 30)) << file_text(path("rt.out.err"));
  usleep(1000000);
  kill(rt, SIGTERM);
  EXPECT_EQ(wait_exit(rt), 0) << file_text(path("rt.out.err"));
  EXPECT_EQ(wait_exit(emulator), 0);
  EXPECT_NE(file_text(path("rt.out.err")).find("disarmed (signal)"), std::string::npos) << file_text(path("rt.out.err"));
  const std::string out = file_text(path("rt.out"));
  EXPECT_NE(out.find("wake-up lateness"), std::string::npos);
  expect_complete_log(out, read_csv(path("rt.csv")));
  // The firmware saw the disarm: not armed at the end, and its watchdog never had to act.
  const Csv plant = read_csv(path("plant.csv"));
  ASSERT_FALSE(plant.rows.empty());
  EXPECT_EQ(plant.rows.back()[plant.column("firmware.armed")], 0);
  EXPECT_EQ(plant.rows.back()[plant.column("firmware.watchdog_trips")], 0);
  EXPECT_EQ(plant.rows.back()[plant.column("firmware.applied.plant.V[0]")], 0);  // the safe value
}

TEST_F(RigLoopback, StuckGyroIsDetected) {
  const std::string rig = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
  const pid_t rt_pid = start_pendulum_rt_first(rig, 3);
  const pid_t emulator = start_pendulum_emulator(rig, 4, {"--fault", "stuck=1:0.01@1.5"});
  const CommandResult rt = finished_rt(rt_pid);
  wait_exit(emulator);
  EXPECT_EQ(rt.exit_code, 1) << rt.err;
  EXPECT_NE(rt.err.find("sensor plant.x[1] is stuck"), std::string::npos) << rt.err;
  const Csv log = read_csv(path("rt.csv"));
  ASSERT_FALSE(log.rows.empty());
  EXPECT_EQ(log.rows.back()[log.column("rig.sensor.plant.x[1]")], 0.01);
}

TEST_F(RigLoopback, GapLongerThanTheTimeOutStopsAShorterOneDoesNot) {
  const std::string rig = private_rig("tests/hwio/rigs/tlip_udp_test.yaml");
  for (const char* gap : {"gap=1:0.03", "gap=1:0.6"}) {  // either side of the 200 ms time-out
    const bool long_gap = std::string(gap) == "gap=1:0.6";
    // rt first: the gap at the emulator's 1 s then comes 1 s after rt armed, not during rt's
    // start-up (which under ASan or load can take longer than 1 s).
    const pid_t rt = start_pendulum_rt_first(rig, 2);
    const pid_t emulator = start_pendulum_emulator(rig, 3.5, {"--fault", gap});
    const CommandResult finished = finished_rt(rt);
    wait_exit(emulator);
    EXPECT_EQ(finished.exit_code, long_gap ? 1 : 0) << gap << ": " << finished.err;
    EXPECT_EQ(finished.err.find("sensor time-out") != std::string::npos, long_gap) << gap << ": " << finished.err;
  }
}

TEST_F(RigLoopback, RigFileWithoutSafetyEnvelopeIsRefused) {
  std::ofstream(path("bad.yaml")) << "rigflow_rig: 1\ntransport: {type: udp, port: 47999}\nreplaces: [plant]\n"
                                     "actuators:\n  - {channel: 0, port: plant.V, scale: 1e-4, safe: 0}\n";
  CommandResult rt = run_rigflow("rt " + source_path("diagrams/tlip_momentum.yaml") + " --rig " + path("bad.yaml"));
  EXPECT_EQ(rt.exit_code, 1);
  EXPECT_NE(rt.err.find("bad.yaml:5:5: error:"), std::string::npos) << rt.err;
  EXPECT_NE(rt.err.find("safety envelope is mandatory"), std::string::npos) << rt.err;
}

// A period no tick can meet (10 ns): both sides' pre-flights refuse it with a plain error that
// names the period and the measured compute time, and exit status 1, which rigflow keeps for
// the user's errors (3 is for its own bugs: issue 21).
TEST_F(RigLoopback, PreflightRefusalIsAPlainErrorOnBothSides) {
  std::string text = file_text(private_rig("tests/hwio/rigs/tlip_udp_test.yaml"));
  const std::string period = "period: 1 ms";
  ASSERT_NE(text.find(period), std::string::npos);
  text.replace(text.find(period), period.size(), "period: 1e-8");
  std::ofstream(path("too_fast.yaml")) << text;
  const CommandResult emulator =
      run_rigflow("rig-emulator --rig " + path("too_fast.yaml") + " --plant " +
                  source_path("diagrams/rigs/tlip_plant.yaml") + " --duration 1");
  const CommandResult rt = run_pendulum_rt(path("too_fast.yaml"), 1);
  for (const CommandResult* side : {&emulator, &rt}) {
    EXPECT_EQ(side->exit_code, 1) << side->err;
    EXPECT_NE(side->err.find("error: pre-flight: the worst compute time"), std::string::npos) << side->err;
    EXPECT_NE(side->err.find("of the period 0.01 us; choose a period of at least"), std::string::npos) << side->err;
    EXPECT_EQ(side->err.find("internal"), std::string::npos) << side->err;
  }
}

}  // namespace
}  // namespace rigflow::testing
