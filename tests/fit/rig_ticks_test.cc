// fit/rig_clock.h, on the rig's ticks (rig.tick): logs made here as the emulator makes them.
// The rig ticks every 1 ms but its ticks 120, 260 and 404 ran late (a late tick covers
// the periods before it: the plant is integrated over them with the actuator held, and one frame
// is sent for them). Its sensor reads a first-order lag's state as its delay-1 sensor blocks do:
// the frame made at a computed tick carries the sample taken at the computed tick before it. The
// host reads every frame once and sends one command per frame; the rig applies at each computed
// tick the command computed from the frame before. The lag is integrated in closed form
// (x(n + 1) = u + (x(n) - u) exp(-2 pi fc h)), so the data is exact; on the rig's ticks the fit
// of fc must come out exact, on the frames counted as ticks (no rig.tick) it must not.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <unistd.h>

#include "blocks/standard_blocks.h"
#include "framework/fit/fit.h"
#include "framework/fit/rig_clock.h"
#include "framework/loader.h"

namespace rigflow::testing {
namespace rig_ticks_test {

constexpr double kCutoff = 5.0, kPeriod = 1e-3;
constexpr int kTicks = 600;
// Past 2^32 - 1 within the log: the 32-bit tick wraps.
constexpr long long kFirstTick = 4294967296LL - 300;

struct LagRun {
  std::set<int> skipped;      // rig ticks a late tick skipped (it covers them and itself)
  std::set<int> unread;       // frames the host never read
  std::set<int> late_command;  // frames whose tick applied the command from two frames back
  bool tick_column = true, applied_column = true;
};

double command_of(int frame) { return frame < 0 ? -0.5 : 1.0 + std::sin(0.3 * frame) + 0.5 * std::sin(0.071 * frame); }

fit::FitData lag_log(const LagRun& run, const std::string& name) {
  // The rig's computed ticks: every tick but those a late tick skipped.
  std::vector<int> computed;
  for (int n = 0; n < kTicks; ++n)
    if (!run.skipped.count(n)) computed.push_back(n);
  const int frames = static_cast<int>(computed.size());
  // The frame whose command the rig applied at frame f's tick (-1: one sent before the log).
  const auto applied_frame = [&](int f) {
    int from = f - (run.late_command.count(f) ? 2 : 1);
    while (from >= 0 && run.unread.count(from)) --from;  // the host computed nothing from it
    return from;
  };
  // The lag driven by the command in force at each rig tick (the one applied at the last
  // computed tick up to it), sampled at every tick.
  const double decay = std::exp(-2 * M_PI * kCutoff * kPeriod);
  std::vector<double> x(kTicks + 1);
  x[0] = 0.2;
  for (int n = 0, f = 0; n < kTicks; ++n) {
    while (f + 1 < frames && computed[f + 1] <= n) ++f;
    const double u = command_of(applied_frame(f));
    x[n + 1] = u + (x[n] - u) * decay;
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / ("rig-ticks-" + std::to_string(::getpid()) + "-" + name)).string();
  {
    std::ofstream file(path);
    file.precision(17);
    file << "# rigflow-rt-log\ntick,t,rig.sensor.y,rig.command.u,rig.sequence,rig.command_sequence"
         << (run.tick_column ? ",rig.tick" : "") << (run.applied_column ? ",rig.applied" : "") << "\n";
    // Host row k reads frame f and sends command 1000 + k, computed from the frame.
    std::vector<int> row_of_frame(frames, -1);
    for (int f = 0, k = 0; f < frames; ++f) {
      if (run.unread.count(f)) continue;
      row_of_frame[f] = k;
      const double sample = x[f == 0 ? 0 : computed[f - 1]];
      const int from = applied_frame(f);
      file << k << "," << k * kPeriod << "," << sample << "," << command_of(f) << "," << (65530 + f) % 65536 << ","
           << 1000 + k;
      if (run.tick_column) file << "," << (kFirstTick + computed[f]) % 4294967296LL;
      if (run.applied_column) file << "," << (from < 0 ? 999 : 1000 + row_of_frame[from]);
      file << "\n";
      ++k;
    }
  }
  fit::FitData log = fit::read_fit_data(path);
  std::filesystem::remove(path);
  return log;
}

constexpr const char* kLagDiagram = "rigflow: 1\nblocks:\n"
                                    "  u: {type: constant, value: 0}\n"
                                    "  plant: {type: low_pass, order: 1, cutoff: 4}\n"
                                    "wires: [u.out -> plant.in]\n";

struct LagFit {
  fit::RigClockLog on_rig;
  fit::FitOutcome outcome;
};

// fc fitted from 4 Hz, the command acting two rows after it is logged (--delay 0.002).
LagFit fit_lag(const fit::FitData& log, bool honour_assumed = true) {
  const fit::ModelBlock model(load_diagram_text(kLagDiagram, "lag.yaml"), "plant", standard_registry());
  LagFit out{fit::on_rig_clock(log, {log.column("rig.sensor.y")}, kPeriod), {}};
  fit::Experiment x;
  x.data = &out.on_rig.data;
  x.inputs = {{model.inputs("plant.in")[0], log.column("rig.command.u")}};
  x.outputs = {{model.outputs("plant.out")[0], log.column("rig.sensor.y"), 0}};
  x.compared = out.on_rig.received;
  x.breaks = out.on_rig.breaks;
  if (honour_assumed) x.assumed_inputs = out.on_rig.assumed;
  fit::FitSettings settings;
  settings.delay = 0.002;
  settings.max_step = 1e-4;
  fit::FitProblem problem(model, {model.parameter("plant.cutoff")}, {x}, settings);
  out.outcome = fit::run_fit(problem, {});
  return out;
}

// Late ticks 120 (covering 118-120), 260 (259-260) and 404 (400-404).
const std::set<int> kSkipped = {118, 119, 259, 400, 401, 402, 403};

TEST(RigTicks, RowsAreTheRigsTicksAndTheTicksAroundALateOneAreNotCompared) {
  LagRun run;
  run.skipped = kSkipped;
  const fit::FitData log = lag_log(run, "rows.csv");
  const fit::RigClockLog on_rig = fit::on_rig_clock(log, {log.column("rig.sensor.y")}, kPeriod);
  ASSERT_TRUE(on_rig.on_ticks);
  ASSERT_EQ(on_rig.data.rows(), kTicks);  // the 32-bit tick wrapped at row 300 and was unwrapped
  EXPECT_EQ(on_rig.skipped, 7);
  EXPECT_EQ(on_rig.late_frames, 3);
  EXPECT_EQ(on_rig.missed, 0);
  for (int m = 0; m < kTicks; ++m) {
    EXPECT_NEAR(on_rig.data.time[m], m * kPeriod, 1e-12) << "tick " << m;
    // No frame at the skipped ticks, and the late tick's frame holds an older sample.
    const bool uncompared = (m >= 118 && m <= 120) || (m >= 259 && m <= 260) || (m >= 400 && m <= 404);
    EXPECT_EQ(on_rig.received[m], uncompared ? 0 : 1) << "tick " << m;
  }
  // Row m's command is the one in force from tick m + 1: at the skipped ticks 118 and 119 (rows
  // 117, 118) the one tick 117 applied (computed from frame 116), at the late tick 120 the one
  // computed from frame 117, the frame before it.
  const int u = log.column("rig.command.u");
  EXPECT_EQ(on_rig.data.columns[u][116], command_of(116));
  for (int m = 117; m <= 118; ++m) EXPECT_EQ(on_rig.data.columns[u][m], command_of(116)) << "row " << m;
  EXPECT_EQ(on_rig.data.columns[u][119], command_of(117));  // applied at the late tick 120
  EXPECT_EQ(on_rig.data.columns[u][120], command_of(118));  // frame 118 was made at tick 120
  EXPECT_EQ(on_rig.said, kTicks - 1);
  EXPECT_EQ(on_rig.late, 0);  // every command as assumed from the frames: the gaps are known
  EXPECT_TRUE(on_rig.assumed.empty());
  EXPECT_TRUE(on_rig.breaks.empty());
}

TEST(RigTicks, WithTheRigsTickTheFitAcrossLateTicksIsExactAndCountingFramesIsNot) {
  LagRun run;
  run.skipped = kSkipped;
  const LagFit ticks = fit_lag(lag_log(run, "ticks.csv"));
  ASSERT_TRUE(ticks.outcome.solve.converged) << ticks.outcome.solve.reason;
  const auto& s = ticks.outcome.statistics;
  std::cout << "on the rig's ticks: fc = " << s.values[0] << " +- " << s.standard_errors[0] << " (truth " << kCutoff << ")\n";
  EXPECT_NEAR(s.values[0], kCutoff, 1e-7 * kCutoff);
  EXPECT_LT(ticks.outcome.rms_after[0][0], 1e-7);

  run.tick_column = false;  // the same run from a rig that does not send its tick
  const LagFit frames = fit_lag(lag_log(run, "frames.csv"));
  ASSERT_TRUE(frames.outcome.solve.converged) << frames.outcome.solve.reason;
  EXPECT_FALSE(frames.on_rig.on_ticks);
  const auto& f = frames.outcome.statistics;
  std::cout << "frames counted as ticks: fc = " << f.values[0] << " +- " << f.standard_errors[0] << "\n";
  EXPECT_GT(std::abs(f.values[0] - kCutoff), 1e-3 * kCutoff);
  EXPECT_GT(frames.outcome.rms_after[0][0], 1e-4);
}

// Frame 300 was never read and the command applied at its tick arrived late (the rig applied the
// one from frame 298 again): the rig's word on it is not heard and the assumption (the command
// from frame 299) is wrong. A segment starts where that command acts, and the fit stays exact;
// without the new segment it does not.
TEST(RigTicks, ASegmentStartsWhereAnAssumedCommandActsSoTheFitStaysExact) {
  LagRun run;
  run.skipped = kSkipped;
  run.unread = {300};
  run.late_command = {300};
  const fit::FitData log = lag_log(run, "assumed.csv");
  const LagFit honoured = fit_lag(log);
  ASSERT_EQ(honoured.on_rig.missed, 1);
  ASSERT_EQ(honoured.on_rig.assumed.size(), 1u);
  ASSERT_TRUE(honoured.outcome.solve.converged) << honoured.outcome.solve.reason;
  EXPECT_NEAR(honoured.outcome.statistics.values[0], kCutoff, 1e-7 * kCutoff);

  const LagFit ignored = fit_lag(log, /*honour_assumed=*/false);
  ASSERT_TRUE(ignored.outcome.solve.converged) << ignored.outcome.solve.reason;
  std::cout << "the assumed command fitted as known: fc = " << ignored.outcome.statistics.values[0] << "\n";
  EXPECT_GT(std::abs(ignored.outcome.statistics.values[0] - kCutoff), 1e-5 * kCutoff);
}

TEST(RigTicks, AFrameWithoutTheTickInALogThatHasItIsRefusedAtItsLine) {
  LagRun run;
  fit::FitData log = lag_log(run, "minus.csv");
  log.columns[log.column("rig.tick")][7] = -1;
  try {
    fit::on_rig_clock(log, {log.column("rig.sensor.y")}, kPeriod);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(":" + std::to_string(log.lines[7]) + ":1: error: rig.tick is -1"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace rig_ticks_test
}  // namespace rigflow::testing
