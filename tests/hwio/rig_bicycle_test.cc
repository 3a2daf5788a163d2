// The bicycle of paper 002 on a loopback rig: the emulated Whipple bicycle with its propeller
// (diagrams/rigs/bicycle_plant.yaml) against `rigflow rt diagrams/bicycle_turn_lq.yaml`.
// Started 5 degrees off the R = 5 m turn's posture, it must stay up and settle on the posture
// that `rigflow turn` computes (lean 0.5839 rad, steer 0.1772 rad, see the diagram), at 6 m/s.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <regex>
#include <string>

#include "tests/hwio/loopback_support.h"

namespace rigflow::testing {
namespace {

TEST_F(RigLoopback, BicycleStaysUpInTheTurn) {
  const std::string rig = private_rig("diagrams/rigs/bicycle_udp.yaml");
  const std::string plant_diagram = source_path("diagrams/rigs/bicycle_plant.yaml");
  // The shared machine's stalls (widen_time_outs); the bicycle rides through a 0.2 s hold of its
  // last command.
  std::string text = file_text(rig);
  widen_time_outs(text);
  // Armed on the first tick inside arm_when: under ASan a third of the periods may be skipped,
  // each skip restarts the 20 ms dwell, and the free bicycle would leave the window meanwhile.
  text.replace(text.find("dwell: 20 ms"), 12, "dwell: 0 s");
  std::ofstream(rig) << text;
  const int period_ms = period_for_this_build(rig, plant_diagram);  // the checks count rows per period
  std::cout << "rig period " << period_ms << " ms" << std::endl;
  text.replace(text.find("period: 1 ms"), 12, "period: " + std::to_string(period_ms) + " ms");
  std::ofstream(rig) << text;
  const CommandResult run = run_against_emulator(source_path("diagrams/bicycle_turn_lq.yaml"), rig, plant_diagram, 3.5, 5);
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out << "the emulator said:\n" << file_text(path("emulator.out"));
  const Csv log = read_csv(path("rt.csv"));
  // 3.5 s of ticks, less the arming. Counted by tick number, not rows: a stall of the machine
  // is an overrun whose skipped periods leave a gap, which expect_complete_log allows.
  expect_complete_log(run.out, log);
  ASSERT_GT(log.rows.back()[log.column("tick")], 3000.0 / period_ms);
  const Csv plant = read_csv(path("plant.csv"));
  const int lean = plant.column("bike.lean[0]"), steer = plant.column("bike.steer[0]"),
            speed = plant.column("bike.forward_speed[0]"), armed = plant.column("firmware.armed");
  ASSERT_GE(lean, 0);
  const int tick = plant.column("tick");
  double worst = 0, last_lean = NAN, last_steer = NAN, last_speed = NAN, first_armed = -1, last_armed = -1;
  for (const auto& row : plant.rows) {
    if (row[armed] == 0) continue;
    if (first_armed < 0) first_armed = row[tick];
    last_armed = row[tick];
    worst = std::max(worst, std::abs(row[lean]));
    last_lean = row[lean];
    last_steer = row[steer];
    last_speed = row[speed];
  }
  ASSERT_GT(last_armed - first_armed, 3000.0 / period_ms);  // in ticks: stalls skip periods
  EXPECT_LT(worst, 0.9) << "the bicycle fell";  // it starts at 0.671 rad
  EXPECT_NEAR(last_lean, 0.5839217482, 0.02);
  EXPECT_NEAR(last_steer, 0.1772256135, 0.02);
  EXPECT_NEAR(last_speed, 6.0, 0.05);
}

}  // namespace
}  // namespace rigflow::testing
