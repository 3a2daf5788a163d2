// Issue 16, part 3, in the loop: `rigflow rt diagrams/tlip_estimated.yaml` against the rig
// emulator's pendulum (diagrams/rigs/tlip_real_sensors_plant.yaml) over loopback UDP, 30 s at
// 1 kHz, with the rig file diagrams/rigs/tlip_real_sensors.yaml. The rig streams only the
// encoder's theta2 and the biased, noisy gyro's theta1' (the emulator's sensor blocks are the
// diagram's); the diagram's Kalman filter estimates the rest. Asserted: the pendulum stays up
// near paper 000's equilibrium at theta2 = -20 deg (theta1 = 7.8 deg, 0.135607 rad: eq. (4),
// docs/pendulum.md), and the estimate in rt's log tracks the true state in the emulator's log.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/hwio/loopback_support.h"
#include "tests/support/sanitizers.h"

namespace rigflow::testing {
namespace rig_estimated_pendulum_test {

constexpr double kThetaOneTrim = 0.135607, kThetaTwoTrim = -20 * M_PI / 180;

// The emulator tick whose encoder reading rt logged at its tick k is k + lag: the lag that makes
// the two logs' encoder columns agree (the clocks start apart by the emulator's start-up).
struct Alignment {
  int lag = 0;
  double mean_mismatch = INFINITY;  // rad, over the ticks compared
};

Alignment align_by_encoder(const std::vector<double>& host, const std::vector<double>& rig) {
  Alignment best;
  for (int lag = 0; lag < 3000; ++lag) {
    double sum = 0;
    int compared = 0;
    for (int k = 500; k < 5000; k += 5) {
      if (k + lag >= static_cast<int>(rig.size()) || std::isnan(host[k]) || std::isnan(rig[k + lag])) continue;
      sum += std::abs(host[k] - rig[k + lag]);
      ++compared;
    }
    if (compared > 500 && sum / compared < best.mean_mismatch) best = {lag, sum / compared};
  }
  return best;
}

// column `name` of `log` by tick (NaN for a tick that was skipped by an overrun).
std::vector<double> by_tick(const Csv& log, const std::string& name) {
  const int tick = log.column("tick"), column = log.column(name);
  EXPECT_GE(column, 0) << name;
  std::vector<double> values;
  if (column < 0 || log.rows.empty()) return values;
  values.assign(static_cast<std::size_t>(log.rows.back()[tick]) + 1, NAN);
  for (const auto& row : log.rows) values[static_cast<std::size_t>(row[tick])] = row[column];
  return values;
}

// Per rt tick: true within kRecoveryTicks after a stall of the loop: a period rt or the
// emulator skipped (NaN in `host_ticks` / `rig_ticks`, the latter at the aligned tick), or the
// host holding one sensors frame for three ticks or more (rig.sequence unchanged over two ticks)
// or missing two or more. The filter's model steps exactly one period per tick, and such a tick
// feeds it a measurement periods off, from which it takes a while to recover. A single frame
// read twice or missed is the two clocks drifting past each other, which a quiet run has too.
constexpr int kRecoveryTicks = 200;

std::vector<char> disturbed_ticks(const std::vector<double>& host_ticks, const std::vector<double>& sequence,
                                  const std::vector<double>& rig_ticks, int lag) {
  std::vector<char> disturbed(host_ticks.size(), 0);
  const auto advance = [&](std::size_t k) {  // frames from the row of tick k - 1 to tick k's
    return std::fmod(sequence[k] - sequence[k - 1] + 65536.0, 65536.0);
  };
  int since = kRecoveryTicks;  // ticks since the last stall
  for (std::size_t k = 0; k < host_ticks.size(); ++k) {
    const std::size_t j = k + static_cast<std::size_t>(lag) + 1;
    bool stalled = std::isnan(host_ticks[k]) || (j < rig_ticks.size() && std::isnan(rig_ticks[j]));
    if (!stalled && k >= 2 && !std::isnan(sequence[k]) && !std::isnan(sequence[k - 1]) && !std::isnan(sequence[k - 2]))
      stalled = (advance(k) == 0 && advance(k - 1) == 0) || advance(k) >= 3;
    since = stalled ? 0 : since + 1;
    disturbed[k] = since < kRecoveryTicks;
  }
  return disturbed;
}

// The filter's estimate in rt's log (`host`) against the true state in the emulator's
// (`plant`), from 2 s after the start. rt's tick k read the frame of emulator tick j = k + lag,
// whose encoder sample the firmware took at tick j - 1; the filter takes it as taken two periods
// before k (its measurement_delay), so x_hat[k] estimates the state at tick j + 1.
struct EstimateErrors {
  int compared = 0, disturbed = 0;  // ticks compared; of them, within kRecoveryTicks after a stall
  // Sums of squared errors and largest errors, over the ticks away from a stall and those after one.
  double sum_of_squares[4] = {0, 0, 0, 0}, sum_of_squares_disturbed[4] = {0, 0, 0, 0};
  double largest[4] = {0, 0, 0, 0}, largest_disturbed[4] = {0, 0, 0, 0};
  int undisturbed() const { return compared - disturbed; }
};

EstimateErrors compare_estimate(const Csv& host, const Csv& plant, int lag) {
  const std::vector<char> disturbed =
      disturbed_ticks(by_tick(host, "tick"), by_tick(host, "rig.sequence"), by_tick(plant, "tick"), lag);
  std::vector<std::vector<double>> estimate, truth;
  for (int i = 0; i < 4; ++i) {
    estimate.push_back(by_tick(host, "filter.x_hat[" + std::to_string(i) + "]"));
    truth.push_back(by_tick(plant, "plant.x[" + std::to_string(i) + "]"));
  }
  EstimateErrors errors;
  for (std::size_t k = 2000; k < estimate[0].size(); ++k) {
    const std::size_t j = k + lag + 1;
    if (j >= truth[0].size() || std::isnan(estimate[0][k]) || std::isnan(truth[0][j])) continue;
    ++errors.compared;
    errors.disturbed += disturbed[k];
    for (int i = 0; i < 4; ++i) {
      const double error = estimate[i][k] - truth[i][j];
      (disturbed[k] ? errors.sum_of_squares_disturbed[i] : errors.sum_of_squares[i]) += error * error;
      double& largest_here = disturbed[k] ? errors.largest_disturbed[i] : errors.largest[i];
      largest_here = std::max(largest_here, std::abs(error));
    }
  }
  return errors;
}

// The errors are judged on the ticks away from a stall, so a run needs enough of them: 5 s.
// This machine is shared (a virtual machine beside others): on 2026-12-25, idle (load 0.4), nine
// runs had 1296 to 15652 of about 27800 ticks after a stall, nearly all of them after periods rt
// itself skipped (10 to 191 in 30 s; docs/pendulum.md). A run with fewer is run again, at most
// kAttempts times.
constexpr int kUndisturbedTicksRequired = 5000, kAttempts = 3;

TEST_F(RigLoopback, EstimatedPendulumStaysUpAndTheEstimateTracksTheTrueState) {
  // The filter and the dlqr are designed for exactly 1 ms; a period the loop skips after an
  // overrun is a step their model does not take. Under AddressSanitizer up to 40 % of the periods
  // are skipped (rig_loopback_test.cc), which no fixed-rate discrete design is meant to survive.
  if (RIGFLOW_UNDER_ASAN) GTEST_SKIP() << "a 1 kHz discrete design needs the periods AddressSanitizer skips";
  std::string text = file_text(private_rig("diagrams/rigs/tlip_real_sensors.yaml"));
  // The shared machine stalls for longer than the real rig's time-outs (rig_bicycle_test.cc).
  widen_time_outs(text);
  // On the bench a hand holds the pendulum at the trim for the 200 ms dwell; the emulated one is
  // free from its first tick and would fall meanwhile, so rt arms on the first frame inside arm_when.
  text.replace(text.find("dwell: 200 ms"), 13, "dwell: 0 s");
  const std::string rig = path("tlip_real_sensors.yaml");
  std::ofstream(rig) << text;
  Csv host, plant;
  EstimateErrors errors;
  for (int attempt = 1; attempt <= kAttempts; ++attempt) {
    const CommandResult run = run_against_emulator(source_path("diagrams/tlip_estimated.yaml"), rig,
                                                    source_path("diagrams/rigs/tlip_real_sensors_plant.yaml"), 30, 31.5);
    ASSERT_EQ(run.exit_code, 0) << run.err << run.out << "the emulator said:\n" << file_text(path("emulator.out"));
    host = read_csv(path("rt.csv"));
    plant = read_csv(path("plant.csv"));
    expect_complete_log(run.out, host);
    expect_ran_to_tick(host, 30000);
    // The two logs lined up by the encoder column: the lag that makes rt's readings the emulator's.
    const Alignment alignment = align_by_encoder(by_tick(host, "encoder.out[0]"), by_tick(plant, "encoder.out[0]"));
    std::cout << "logs aligned at lag " << alignment.lag << " ticks, mean encoder mismatch "
              << alignment.mean_mismatch << " rad" << std::endl;
    ASSERT_LT(alignment.mean_mismatch, 3e-4) << "the two logs' encoder readings do not line up";
    errors = compare_estimate(host, plant, alignment.lag);
    ASSERT_GT(errors.compared, 20000);
    std::cout << "attempt " << attempt << ": " << errors.disturbed << " of " << errors.compared
              << " ticks compared lie within " << kRecoveryTicks
              << " ticks after a stall (a skipped period, a frame held three ticks or two missed)" << std::endl;
    if (errors.undisturbed() >= kUndisturbedTicksRequired) break;
  }
  ASSERT_GE(errors.undisturbed(), kUndisturbedTicksRequired) << "the machine was too busy for a 1 kHz loop";

  // Balanced: over every armed tick of the emulator, and near the trim in the last second.
  const int armed = plant.column("firmware.armed"), tick = plant.column("tick");
  ASSERT_GE(armed, 0);
  const double trim[4] = {kThetaOneTrim, 0, kThetaTwoTrim, 0};
  double worst[4] = {0, 0, 0, 0}, last_second[4] = {0, 0, 0, 0}, last_armed = -1;
  for (const auto& row : plant.rows)
    if (row[armed] != 0) last_armed = row[tick];
  for (const auto& row : plant.rows) {
    if (row[armed] == 0) continue;
    for (int i = 0; i < 4; ++i) {
      const double off = std::abs(row[plant.column("plant.x[" + std::to_string(i) + "]")] - trim[i]);
      worst[i] = std::max(worst[i], off);
      if (row[tick] > last_armed - 1000) last_second[i] = std::max(last_second[i], off);
    }
  }
  std::cout << "off the trim, worst / in the last second: theta1 " << worst[0] << " / " << last_second[0]
            << " rad, theta1' " << worst[1] << " / " << last_second[1] << " rad/s, theta2 " << worst[2] << " / "
            << last_second[2] << " rad, theta2' " << worst[3] << " / " << last_second[3] << " rad/s" << std::endl;
  EXPECT_LT(worst[0], 0.12) << "the lower link left its equilibrium";
  EXPECT_LT(worst[2], 0.3) << "the waist left its trim";
  const double settled[4] = {0.02, 0.15, 0.05, 0.3};  // the offline test's bounds (docs/pendulum.md)
  for (int i = 0; i < 4; ++i) EXPECT_LT(last_second[i], settled[i]) << "state " << i;

  // About five times the RMS and four times the largest error of an unloaded run, both over the
  // ticks away from a stall: docs/pendulum.md.
  const double rms_bound[4] = {1e-3, 5e-3, 4e-4, 5e-3}, largest_bound[4] = {3e-3, 0.06, 3e-3, 0.12};
  for (int i = 0; i < 4; ++i) {
    const double rms = std::sqrt(errors.sum_of_squares[i] / errors.undisturbed());
    const double rms_of_every_tick =
        std::sqrt((errors.sum_of_squares[i] + errors.sum_of_squares_disturbed[i]) / errors.compared);
    std::cout << "state " << i << ": estimation error RMS " << rms << ", largest " << errors.largest[i]
              << " (over every tick: RMS " << rms_of_every_tick << "; largest after a stall "
              << errors.largest_disturbed[i] << ")" << std::endl;
    EXPECT_LT(rms, rms_bound[i]) << "state " << i;
    EXPECT_LT(errors.largest[i], largest_bound[i]) << "state " << i;
  }
  // The gyro's bias, 0.005 rad/s at the start (the plant file), learnt by the filter's fifth state.
  const std::vector<double> bias = by_tick(host, "filter.x_hat[4]");
  ASSERT_FALSE(bias.empty());
  EXPECT_NEAR(bias.back(), 0.005, 1.5e-3);
}

}  // namespace rig_estimated_pendulum_test
}  // namespace rigflow::testing
