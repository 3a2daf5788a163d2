// fit/rig_clock.h: an rt log put back on the rig's ticks by the sensor frames' sequence numbers.
// The log below is written by hand: the host re-reads frame 65535 (two host ticks before the
// next frame arrived), misses frame 1 (two frames between two host ticks), and the 16-bit
// sequence wraps from 65535 to 0. Then logs where the rig names the command it applied
// (rig.applied) and one command took effect a tick late: the re-timed commands follow the rig's
// word, and a fit on them is exact where the assumption without it is not.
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
namespace rig_clock_test {

TEST(RigClock, RowsBecomeRigTicksWithRereadFramesDroppedAndMissedFramesNotCompared) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("rig-clock-" + std::to_string(::getpid()) + ".csv")).string();
  {
    std::ofstream file(path);
    file << "# rigflow-rt-log\ntick,t,rig.sensor.y,rig.command.u,rig.sequence\n";
    // host row: sequence read, its sensor value (10 x the rig tick), the command computed from it
    const int sequence[] = {65534, 65535, 65535, 0, 2, 3};
    const double sensor[] = {0, 10, 10, 20, 40, 50}, command[] = {1, 2, 3, 4, 5, 6};
    for (int k = 0; k < 6; ++k)
      file << k << "," << k * 0.001 << "," << sensor[k] << "," << command[k] << "," << sequence[k] << "\n";
  }
  const fit::FitData log = fit::read_fit_data(path);
  const int y = log.column("rig.sensor.y"), u = log.column("rig.command.u");
  const fit::RigClockLog on_rig = fit::on_rig_clock(log, {y});
  // Rig ticks 65534, 65535, 0, 1, 2, 3: six rows.
  ASSERT_EQ(on_rig.data.rows(), 6);
  EXPECT_EQ(on_rig.repeated, 1);
  EXPECT_EQ(on_rig.missed, 1);
  const std::vector<char> received = {1, 1, 1, 0, 1, 1};
  EXPECT_EQ(on_rig.received, received);
  for (int m = 0; m < 6; ++m) {
    EXPECT_NEAR(on_rig.data.time[m], m * 0.001, 1e-15);
    if (received[m]) {
      EXPECT_EQ(on_rig.data.columns[y][m], 10.0 * m) << "tick " << m;  // the frame's own value
    }
  }
  // The command after each tick: the last one computed from a frame up to it (the re-read frame's
  // second command, 3, replaced the first; nothing new after the missed frame: still 4).
  const std::vector<double> commands = {1, 3, 4, 4, 5, 6};
  EXPECT_EQ(on_rig.data.columns[u], commands);
  std::filesystem::remove(path);
}

TEST(RigClock, ALogWithoutSequenceNumbersIsRefusedAtItsHeader) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("rig-clock-none-" + std::to_string(::getpid()) + ".csv")).string();
  {
    std::ofstream file(path);
    file << "# rigflow-rt-log\ntick,t,rig.sensor.y\n0,0,1\n1,0.001,2\n";
  }
  const fit::FitData log = fit::read_fit_data(path);
  try {
    fit::on_rig_clock(log, {log.column("rig.sensor.y")});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2:1: error: the log has no column 'rig.sequence'"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

// The host skipped two periods (its ticks 3 and 4) and read frames 0, 1, 2, 5, 6: its rows span
// 6 ms in 5 rows. On the rig's clock the rows are the rig's 7 ticks, 1 ms apart (the rig's period),
// not 1.5 ms (the host rows' mean spacing).
TEST(RigClock, TheRowsAreTheRigsPeriodApartWhereTheHostSkippedPeriods) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("rig-clock-gap-" + std::to_string(::getpid()) + ".csv")).string();
  {
    std::ofstream file(path);
    file << "# rigflow-rt-log\ntick,t,rig.sensor.y,rig.command.u,rig.sequence\n";
    for (const int k : {0, 1, 2, 5, 6}) file << k << "," << k * 0.001 << "," << k << "," << k << "," << k << "\n";
  }
  const fit::FitData log = fit::read_fit_data(path);
  const fit::RigClockLog on_rig = fit::on_rig_clock(log, {log.column("rig.sensor.y")}, 0.001);
  ASSERT_EQ(on_rig.data.rows(), 7);
  for (int m = 0; m < 7; ++m) EXPECT_NEAR(on_rig.data.time[m], m * 0.001, 1e-15) << "tick " << m;
  EXPECT_EQ(on_rig.missed, 2);
  std::filesystem::remove(path);
}

std::string rig_clock_temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rig-clock-" + std::to_string(::getpid()) + "-" + name)).string();
}

// Host rows 0..5 read frames 0..5 and send commands 1..6 as command frames 65534, 65535, 0, 1,
// 2, 3 (wrapping). The rig applies at tick s the command sent at row s - 1, except at tick 3,
// where row 2's command arrived late: it applied row 1's again. Frame 0 names a command sent
// before the log began. `said` false: a rig that does not send the field (-1 logged).
fit::FitData late_command_log(bool said) {
  const std::string path = rig_clock_temp(said ? "said.csv" : "unsaid.csv");
  {
    std::ofstream file(path);
    file << "# rigflow-rt-log\ntick,t,rig.sensor.y,rig.command.u,rig.sequence,rig.applied,rig.command_sequence\n";
    const int sent[] = {65534, 65535, 0, 1, 2, 3}, applied[] = {65533, 65534, 65535, 65535, 1, 2};
    for (int k = 0; k < 6; ++k)
      file << k << "," << k * 0.001 << "," << 10 * k << "," << k + 1 << "," << 200 + k << "," << (said ? applied[k] : -1)
           << "," << sent[k] << "\n";
  }
  fit::FitData log = fit::read_fit_data(path);
  std::filesystem::remove(path);
  return log;
}

TEST(RigClock, WhereTheRigNamesTheAppliedCommandTheRowsTakeIt) {
  const fit::FitData log = late_command_log(true);
  const fit::RigClockLog on_rig = fit::on_rig_clock(log, {log.column("rig.sensor.y")});
  ASSERT_EQ(on_rig.data.rows(), 6);
  // Row m: the command applied at tick m + 1, as frame m + 1 names it; the last row has no
  // frame after it and keeps the assumption (row 5's own command).
  const std::vector<double> commands = {1, 2, 2, 4, 5, 6};
  EXPECT_EQ(on_rig.data.columns[log.column("rig.command.u")], commands);
  EXPECT_EQ(on_rig.said, 5);
  EXPECT_EQ(on_rig.late, 1);
}

TEST(RigClock, ARigThatDoesNotNameItKeepsTheAssumption) {
  const fit::FitData log = late_command_log(false);
  const fit::RigClockLog on_rig = fit::on_rig_clock(log, {log.column("rig.sensor.y")});
  const std::vector<double> commands = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(on_rig.data.columns[log.column("rig.command.u")], commands);
  EXPECT_EQ(on_rig.said, 0);
  EXPECT_EQ(on_rig.late, 0);
}

// A rig whose sensor reads its actuator: frame s carries y = k * u(s), u(s) the command applied
// at its tick s (so --delay is one row). The host computes command c(r) = 1 + sin(0.3 r) from
// frame r and the rig applies it at tick r + 1, except at the late ticks, where c(r) arrived
// after the tick and the rig applied c(r - 1) again. Exact data: fitted on the commands the rig
// names, k comes out exact; on the assumption, the late ticks bias it and leave residuals.
constexpr double kGain = 2.5;
const std::set<int> kLateTicks = {40, 90, 91, 150, 230};

fit::FitData actuator_sensor_log(const std::string& name, bool logged_applied) {
  const std::string path = rig_clock_temp(name);
  {
    std::ofstream file(path);
    file.precision(17);
    file << "# rigflow-rt-log\ntick,t,rig.sensor.y,rig.command.u,rig.sequence,rig.command_sequence"
         << (logged_applied ? ",rig.applied" : "") << "\n";
    const auto command = [](int r) { return r < 0 ? -3.0 : 1.0 + std::sin(0.3 * r); };
    const auto applied_row = [](int s) { return kLateTicks.count(s) ? s - 2 : s - 1; };  // the row whose command tick s applied
    for (int r = 0; r < 300; ++r) {
      file << r << "," << r * 0.001 << "," << kGain * command(applied_row(r)) << "," << command(r) << "," << r << ","
           << 1000 + r;
      if (logged_applied) file << "," << 1000 + applied_row(r);
      file << "\n";
    }
  }
  fit::FitData log = fit::read_fit_data(path);
  std::filesystem::remove(path);
  return log;
}

constexpr const char* kGainDiagram = "rigflow: 1\nblocks:\n"
                                     "  u: {type: constant, value: 0}\n"
                                     "  plant: {type: gain, k: 1}\n"
                                     "wires: [u.out -> plant.in]\n";

fit::FitOutcome fit_gain_on_rig_clock(const fit::FitData& log, int* late) {
  const fit::ModelBlock model(load_diagram_text(kGainDiagram, "gain.yaml"), "plant", standard_registry());
  const fit::RigClockLog on_rig = fit::on_rig_clock(log, {log.column("rig.sensor.y")});
  *late = on_rig.late;
  fit::Experiment x;
  x.data = &on_rig.data;
  x.inputs = {{model.inputs("plant.in")[0], log.column("rig.command.u")}};
  x.outputs = {{model.outputs("plant.out")[0], log.column("rig.sensor.y"), -1}};
  x.compared = on_rig.received;
  fit::FitSettings settings;
  settings.delay = 0.001;
  fit::FitProblem problem(model, {model.parameter("plant.k")}, {x}, settings);
  return fit::run_fit(problem, {});
}

TEST(RigClock, ALateCommandNamedByTheRigLeavesTheFitExactAndUnnamedBiasesIt) {
  int late = 0;
  const fit::FitOutcome named = fit_gain_on_rig_clock(actuator_sensor_log("named.csv", true), &late);
  ASSERT_TRUE(named.solve.converged) << named.solve.reason;
  EXPECT_EQ(late, static_cast<int>(kLateTicks.size()));
  EXPECT_NEAR(named.statistics.values[0], kGain, 1e-9 * kGain);
  EXPECT_LT(named.rms_after[0][0], 1e-9);

  const fit::FitOutcome assumed = fit_gain_on_rig_clock(actuator_sensor_log("assumed.csv", false), &late);
  ASSERT_TRUE(assumed.solve.converged) << assumed.solve.reason;
  EXPECT_EQ(late, 0);
  const auto& s = assumed.statistics;
  std::cout << "without rig.applied: k = " << s.values[0] << " +- " << s.standard_errors[0] << " (truth " << kGain << ")\n";
  // Five late ticks in 300 (a few tenths of a volt each): k 0.13 % off, residuals left.
  EXPECT_GT(std::abs(s.values[0] - kGain), 5e-4 * kGain);
  EXPECT_GT(assumed.rms_after[0][0], 1e-3);
}

}  // namespace rig_clock_test
}  // namespace rigflow::testing
