// The bicycle of paper 002 on a loopback rig that streams only its real sensors: the emulated
// Whipple bicycle read by a lean-rate gyro, a steering encoder and a wheel speed sensor
// (diagrams/rigs/bicycle_real_sensors_plant.yaml, the same sensor blocks as the diagram)
// against `rigflow rt diagrams/bicycle_estimated.yaml`, whose Kalman filter estimates the lean,
// the steer rate and the gyro bias. Started 5 degrees off the R = 5 m turn's optimal posture
// (lean 0.5839 rad, steer 0.1772 rad at 6 m/s: paper 002's Fig. 2, bicycle_turn_lq.yaml), it
// must settle on that posture, and the estimate must track the emulator's true state.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <string>

#include "tests/hwio/loopback_support.h"

namespace rigflow::testing {
namespace rig_bicycle_sensors {

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

// A copy of a diagram whose discrete blocks (sensors, filter) run at the rig's period: under
// AddressSanitizer the period grows to 3-4 ms, and a 1 ms filter would be hit at 3 ms steps.
std::string at_period(const std::string& text, int period_ms) {
  std::string copy = text;
  replace_all(copy, "period: 1 ms", "period: " + std::to_string(period_ms) + " ms");
  replace_all(copy, "h: 1e-3 ", "h: " + std::to_string(period_ms) + "e-3 ");
  return copy;
}

constexpr double kLeanTurn = 0.5839217482, kSteerTurn = 0.1772256135;  // rad
constexpr double kBias = 0.005;                                        // rad/s, the plant's gyro bias
// Bounds on the RMS of x_hat - x from 1 s after arming to the end (rad, rad/s), about 2.5 times
// those measured (docs/bicycle.md, printed below). They are larger than the offline test's in
// the lean rate: the start's transient, whose tail is inside the window, decays more slowly
// over the link (from 2 s on the two runs agree). The posture within 5e-3 rad: the offline
// bound and the last tick's noise.
constexpr double kRmsBound[4] = {2.5e-3, 6e-4, 7.5e-3, 5e-3};
constexpr double kPostureBound = 5e-3;

TEST_F(RigLoopback, BicycleHoldsTheTurnFromItsRealSensors) {
  const std::string rig = private_rig("diagrams/rigs/bicycle_real_sensors.yaml");
  std::string text = file_text(rig);
  // As rig_bicycle_test.cc: the shared machine stalls for about 0.1 s at times, longer than the
  // real rig's 10 ms sensor time-out, so twice that; the bicycle rides through a 0.2 s hold.
  widen_time_outs(text);
  // Armed on the first tick: while unarmed the motors get the safe 0 but the diagram's filter
  // is fed the regulator's commands, so every unarmed tick misleads the estimate, and the free
  // bicycle leaves the posture meanwhile (under ASan each skipped period restarts a dwell).
  text.replace(text.find("dwell: 20 ms"), 12, "dwell: 0 s");
  std::ofstream(rig) << text;
  const std::string plant_one_ms = file_text(source_path("diagrams/rigs/bicycle_real_sensors_plant.yaml"));
  const std::string plant = path("bicycle_real_sensors_plant.yaml");
  std::ofstream(plant) << plant_one_ms;
  const int period_ms = period_for_this_build(rig, plant);
  std::cout << "rig period " << period_ms << " ms" << std::endl;
  text.replace(text.find("period: 1 ms"), 12, "period: " + std::to_string(period_ms) + " ms");
  std::ofstream(rig) << text;
  std::ofstream(plant) << at_period(plant_one_ms, period_ms);
  const std::string diagram = path("bicycle_estimated.yaml");
  std::ofstream(diagram) << at_period(file_text(source_path("diagrams/bicycle_estimated.yaml")), period_ms);

  const CommandResult run = run_against_emulator(diagram, rig, plant, 4.5, 6);
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out << "the emulator said:\n" << file_text(path("emulator.out"));
  const Csv log = read_csv(path("rt.csv"));
  expect_complete_log(run.out, log);
  ASSERT_GT(log.rows.back()[log.column("tick")], 4000.0 / period_ms);

  // The true state of each sensor frame, by its sequence number: the emulator's row that sent it.
  const Csv truth = read_csv(path("plant.csv"));
  const int sent = truth.column("firmware.sequence"), armed = truth.column("firmware.armed");
  ASSERT_GE(sent, 0);
  ASSERT_GE(armed, 0);
  std::map<long, std::array<double, 4>> state_of_frame;
  double worst_lean = 0, last_lean = NAN, last_steer = NAN, last_speed = NAN;
  for (const auto& row : truth.rows) {
    std::array<double, 4> x{};
    for (int j = 0; j < 4; ++j) x[j] = row[truth.column("bike.state[" + std::to_string(j) + "]")];
    state_of_frame[static_cast<long>(row[sent])] = x;
    if (row[armed] == 0) continue;
    worst_lean = std::max(worst_lean, std::abs(x[0] - kLeanTurn));
    last_lean = x[0];
    last_steer = x[1];
    last_speed = row[truth.column("bike.forward_speed[0]")];
  }
  EXPECT_LT(worst_lean, 0.2) << "the bicycle fell";  // it starts 0.087 rad off
  EXPECT_NEAR(last_lean, kLeanTurn, kPostureBound);
  EXPECT_NEAR(last_steer, kSteerTurn, kPostureBound);
  EXPECT_NEAR(last_speed, 6.0, 0.05);

  // The estimate on each rt tick against the true state when its frame was sent.
  const int sequence = log.column("rig.sequence"), t = log.column("t");
  double squared[4] = {}, last_bias = NAN;
  int compared = 0;
  for (const auto& row : log.rows) {
    last_bias = row[log.column("filter.x_hat[4]")];
    const auto frame = state_of_frame.find(static_cast<long>(row[sequence]));
    if (row[t] < 1.0 || frame == state_of_frame.end()) continue;
    for (int j = 0; j < 4; ++j) {
      const double error = row[log.column("filter.x_hat[" + std::to_string(j) + "]")] - frame->second[j];
      squared[j] += error * error;
    }
    ++compared;
  }
  ASSERT_GT(compared, 3000.0 / period_ms);
  const char* names[4] = {"lean (rad)", "steer (rad)", "lean rate (rad/s)", "steer rate (rad/s)"};
  std::cout << "HIL, " << compared << " ticks compared; RMS of x_hat - x after 1 s:";
  for (int j = 0; j < 4; ++j) {
    const double rms = std::sqrt(squared[j] / compared);
    std::cout << " " << names[j] << " " << rms;
    EXPECT_LT(rms, kRmsBound[j]) << names[j];
  }
  std::cout << "; last lean " << last_lean << ", steer " << last_steer << ", bias estimate " << last_bias
            << std::endl;
  EXPECT_NEAR(last_bias, kBias, 2e-3);
}

}  // namespace rig_bicycle_sensors
}  // namespace rigflow::testing
