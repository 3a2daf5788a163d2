// The bicycle of paper 002 on a loopback rig: the emulated Whipple bicycle with its propeller
// (diagrams/rigs/bicycle_plant.yaml) against `rigflow rt diagrams/bicycle_turn_lq.yaml`.
// Started 5 degrees off the R = 5 m turn's posture, it must stay up and settle on the posture
// that `rigflow turn` computes (lean 0.5839 rad, steer 0.1772 rad, see the diagram), at 6 m/s.
#include <cmath>
#include <string>

#include "tests/hwio/loopback_support.h"

namespace rigflow::testing {
namespace {

// The period the rig runs at in this build. Under AddressSanitizer at -O1 the emulator's
// bicycle step costs about 0.9-1.1 ms (measured by its pre-flight), so the rig's 1 ms period
// is refused there; 2 ms keeps the pre-flight's 80 % budget with room (issue 21).
#if defined(__SANITIZE_ADDRESS__)
constexpr int kPeriodMilliseconds = 2;
#else
constexpr int kPeriodMilliseconds = 1;
#endif

TEST_F(RigLoopback, BicycleStaysUpInTheTurn) {
  const std::string rig = private_rig("diagrams/rigs/bicycle_udp.yaml");
  // The shared test machine stalls for longer than the real rig's 10 ms time-out.
  std::string text = file_text(rig);
  text.replace(text.find("sensor_timeout: 10 ms"), 21, "sensor_timeout: 100 ms");
  text.replace(text.find("watchdog: 50 ms"), 15, "watchdog: 150 ms");
  text.replace(text.find("period: 1 ms"), 12, "period: " + std::to_string(kPeriodMilliseconds) + " ms");
  std::ofstream(rig) << text;
  const pid_t emulator = spawn_rigflow({"rig-emulator", "--rig", rig, "--plant", source_path("diagrams/rigs/bicycle_plant.yaml"),
                                        "--duration", "5", "--log", path("plant.csv")},
                                       path("emulator.out"));
  CommandResult rt = run_rigflow("rt " + source_path("diagrams/bicycle_turn_lq.yaml") + " --rig " + rig +
                                 " --duration 3.5 --log " + path("rt.csv"));
  EXPECT_EQ(wait_exit(emulator), 0) << file_text(path("emulator.out.err"));
  ASSERT_EQ(rt.exit_code, 0) << rt.err << rt.out;
  const Csv log = read_csv(path("rt.csv"));
  ASSERT_GT(log.rows.size(), 3000u / kPeriodMilliseconds);  // 3.5 s of ticks, less the arming
  expect_complete_log(rt.out, log);
  const Csv plant = read_csv(path("plant.csv"));
  const int lean = plant.column("bike.lean[0]"), steer = plant.column("bike.steer[0]"),
            speed = plant.column("bike.forward_speed[0]"), armed = plant.column("firmware.armed");
  ASSERT_GE(lean, 0);
  double worst = 0, last_lean = NAN, last_steer = NAN, last_speed = NAN;
  long armed_rows = 0;
  for (const auto& row : plant.rows) {
    if (row[armed] == 0) continue;
    ++armed_rows;
    worst = std::max(worst, std::abs(row[lean]));
    last_lean = row[lean];
    last_steer = row[steer];
    last_speed = row[speed];
  }
  ASSERT_GT(armed_rows, 3000 / kPeriodMilliseconds);
  EXPECT_LT(worst, 0.9) << "the bicycle fell";  // it starts at 0.671 rad
  EXPECT_NEAR(last_lean, 0.5839217482, 0.02);
  EXPECT_NEAR(last_steer, 0.1772256135, 0.02);
  EXPECT_NEAR(last_speed, 6.0, 0.05);
}

}  // namespace
}  // namespace rigflow::testing
