// Issue 16's scenario with real processes on 127.0.0.1: the rig emulator's pendulum lies fallen
// when `rigflow rt diagrams/tlip_momentum.yaml --rig diagrams/rigs/tlip_udp.yaml` starts. The
// shipped rig file's arm_when keeps rt from ever arming: the firmware only ever applies the
// safe 0 V, and `--arm-timeout` ends the run with exit status 1 and the term that failed;
// `rigflow replay` reproduces the run's safe commands.
// (Limits, saturation and disarm_when_lost tick by tick: rig_interlock_loop_test.cc.)
#include <cmath>
#include <regex>
#include <string>

#include "tests/hwio/loopback_support.h"

namespace rigflow::testing {
namespace rig_interlock_test {

TEST_F(RigLoopback, AFallenPendulumIsNeverArmedAndTheArmTimeOutEndsTheRun) {
  std::string rig = file_text(private_rig("diagrams/rigs/tlip_udp.yaml"));
  // The shared test machine stalls for longer than the real rig's time-outs (see
  // rig_bicycle_test.cc); the interlocks are what this test is about.
  widen_time_outs(rig);
  std::ofstream(path("tlip_udp.yaml")) << rig;
  std::string plant = file_text(source_path("diagrams/rigs/tlip_plant.yaml"));
  const std::string upright = "initial: [0.1370, -0.0015, -0.3517, 0.0]";
  ASSERT_NE(plant.find(upright), std::string::npos);
  // Lying on the floor: theta1 at the plant file's tilt stop.
  plant.replace(plant.find(upright), upright.size(), "initial: [90 deg, 0.0, -0.3517, 0.0]");
  std::ofstream(path("fallen_plant.yaml")) << plant;

  const pid_t rt = start_pendulum_rt_first(path("tlip_udp.yaml"), 6, {"--arm-timeout", "1"});
  const pid_t emulator = spawn_rigflow({"rig-emulator", "--rig", path("tlip_udp.yaml"), "--plant",
                                        path("fallen_plant.yaml"), "--duration", "4", "--log", path("plant.csv")},
                                       path("emulator.out"));
  const CommandResult run = finished_rt(rt);
  EXPECT_EQ(wait_exit(emulator), 0) << file_text(path("emulator.out.err"));
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(run.err.find("rt: armed"), std::string::npos) << run.err;
  std::smatch stop;
  ASSERT_TRUE(std::regex_search(run.err, stop,
                                std::regex("error: not armed within the arm time-out of 1 s: at tick (\\d+) \\(")))
      << run.err;
  EXPECT_NE(run.err.find("does not hold; its term 'abs("), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("actuators set to their safe values"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("saturation: plant.V[0] clipped in 0 of 0 armed ticks"), std::string::npos) << run.out;

  // rt's log: never armed, only the safe 0 V sent, and the last tick is the one that gave up:
  // the first computed tick at or after 1 s (an overrun may have skipped tick 1000 itself).
  const Csv log = read_csv(path("rt.csv"));
  expect_complete_log(run.out, log);
  const int armed = log.column("rig.armed"), command = log.column("rig.command.plant.V[0]"), tick = log.column("tick");
  ASSERT_GE(armed, 0);
  for (const auto& row : log.rows) {
    ASSERT_EQ(row[armed], 0) << "tick " << row[tick];
    ASSERT_EQ(row[command], 0) << "tick " << row[tick];
  }
  EXPECT_EQ(log.rows.back()[tick], std::stod(stop[1].str()));
  EXPECT_GE(log.rows.back()[tick], 1000);
  if (log.rows.size() >= 2) {
    EXPECT_LT(log.rows.end()[-2][tick], 1000);
  }
  // Replay reproduces the run: on its unarmed ticks the commands are the safe values, not the
  // controller's (which asked for the 12 V limit all along).
  const CommandResult replay = run_rigflow("replay " + source_path("diagrams/tlip_momentum.yaml") + " --log " +
                                           path("rt.csv") + " --rig " + path("tlip_udp.yaml"));
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_NE(replay.out.find("reproduced bit for bit"), std::string::npos) << replay.out << replay.err;
  // The plant's side: the pendulum stayed far outside the window and the motor was never armed.
  const Csv emulated = read_csv(path("plant.csv"));
  ASSERT_FALSE(emulated.rows.empty());
  const int theta1 = emulated.column("plant.x[0]"), applied = emulated.column("firmware.applied.plant.V[0]"),
            firmware_armed = emulated.column("firmware.armed");
  for (const auto& row : emulated.rows) {
    ASSERT_EQ(row[firmware_armed], 0);
    ASSERT_EQ(row[applied], 0);
    ASSERT_GT(std::abs(row[theta1] - 0.1356), 0.03);
  }
}

// A limit crossed while armed, seen in rt's own log: θ2's upper limit is moved to −0.3505 rad,
// between Table 2's start (−0.3517) and the trim the controller brings it to (−0.349), so a
// balancing run must cross it (a falling one crosses another limit first). The stop comes on
// the tick whose sensor frame first lies outside a limit: the log's last row.
TEST_F(RigLoopback, ALimitCrossedWhileArmedStopsOnTheTickOfTheCrossing) {
  std::string rig = file_text(private_rig("diagrams/rigs/tlip_udp.yaml"));
  widen_time_outs(rig);
  const std::string theta2_limits = "limits: [-1.2, 1.2]";
  ASSERT_NE(rig.find(theta2_limits), std::string::npos);
  rig.replace(rig.find(theta2_limits), theta2_limits.size(), "limits: [-1.2, -0.3505]");
  // No dwell: under ASan a third of the periods may be skipped, and each skip restarts it.
  ASSERT_NE(rig.find("dwell: 20 ms"), std::string::npos);
  rig.replace(rig.find("dwell: 20 ms"), 12, "dwell: 0 s");
  std::ofstream(path("tlip_udp.yaml")) << rig;
  const pid_t rt = start_pendulum_rt_first(path("tlip_udp.yaml"), 8, {"--arm-timeout", "5"});
  const pid_t emulator = start_pendulum_emulator(path("tlip_udp.yaml"), 10, {"--log", path("plant.csv")});
  const CommandResult run = finished_rt(rt);
  kill(emulator, SIGTERM);
  wait_exit(emulator);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("rt: armed at tick"), std::string::npos) << run.err;
  std::smatch stop;
  ASSERT_TRUE(std::regex_search(run.err, stop, std::regex("error: sensor limit: channel (\\d) \\(plant\\.x\\[\\d\\], \\w+\\) "
                                                          "reads \\S+ at tick (\\d+) ")))
      << run.err;
  const Csv log = read_csv(path("rt.csv"));
  expect_complete_log(run.out, log);
  const int tick = log.column("tick"), armed = log.column("rig.armed");
  const double lowest[4] = {-0.15, -1.7, -1.2, -8}, highest[4] = {0.45, 1.7, -0.3505, 8};  // as in tlip_udp.yaml here
  std::size_t crossing = log.rows.size();
  int channel = -1;
  for (std::size_t r = 0; r < log.rows.size() && channel < 0; ++r) {
    if (log.rows[r][armed] == 0) continue;
    for (int s = 0; s < 4; ++s) {
      const double value = log.rows[r][log.column("rig.sensor.plant.x[" + std::to_string(s) + "]")];
      if (value < lowest[s] || value > highest[s]) {
        crossing = r;
        channel = s;
        break;
      }
    }
  }
  ASSERT_LT(crossing, log.rows.size()) << "no armed row outside the limits";
  EXPECT_EQ(crossing, log.rows.size() - 1) << "the run went on after the crossing";
  EXPECT_EQ(std::to_string(channel), stop[1].str());
  EXPECT_EQ(log.rows[crossing][tick], std::stod(stop[2].str()));
  // The firmware got the safe values: its motor is at 0 V at the end of its log.
  const Csv plant = read_csv(path("plant.csv"));
  ASSERT_FALSE(plant.rows.empty());
  EXPECT_EQ(plant.rows.back()[plant.column("firmware.applied.plant.V[0]")], 0);
  EXPECT_EQ(plant.rows.back()[plant.column("firmware.armed")], 0);
}

}  // namespace rig_interlock_test
}  // namespace rigflow::testing
