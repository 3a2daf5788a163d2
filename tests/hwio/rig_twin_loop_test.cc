// `rigflow rt --twin` with real processes on 127.0.0.1: the pendulum's controller
// (diagrams/tlip_momentum.yaml) against the rig emulator, with the twin simulating the plant
// beside the rig. Against the same plant the residuals stay small; against a plant whose rotor
// is 20 % heavier than the diagram's (Jm 0.018 instead of tlip's 0.015) they are more than ten
// times larger, on the ticks away from the shared machine's stalls. A stopping alarm puts the
// rig in its safe state and ends rt with status 1. (The twin's arithmetic against the offline
// simulator, and its alarms tick by tick: rig_twin_test.cc.)
#include <cmath>
#include <cstdint>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

#include "tests/hwio/loopback_support.h"
#include "tests/support/sanitizers.h"

namespace rigflow::testing {
namespace rig_twin_loop_test {

// Per row of rt's log: true from a stall of the loop until one resynchronisation interval
// (`resync_ticks`) after it. A stall is a period rt skipped (a gap in `tick`), the rig's tick
// advancing by three periods or more from one row to the next (the emulator skipped periods, or
// two frames were missed), or one frame held for three ticks (`rig.tick` the same in three rows).
// Over a stall the twin, which steps on rt's ticks, and the rig, on its own, disagree on when
// each command acted, and the difference grows with the unstable plant until the next resync
// puts the model back on the measured state. A single frame read twice or missed is the two
// clocks drifting past each other, which a quiet run has too.
std::vector<char> after_a_stall(const Csv& log, std::int64_t resync_ticks) {
  const int tick = log.column("tick"), rig_tick = log.column("rig.tick");
  EXPECT_GE(tick, 0);
  EXPECT_GE(rig_tick, 0);
  std::vector<char> disturbed(log.rows.size(), 0);
  if (tick < 0 || rig_tick < 0) return disturbed;
  double last_stall = -1e300;  // rt's tick of the last stall
  for (std::size_t r = 1; r < log.rows.size(); ++r) {
    const auto& row = log.rows[r];
    const auto& previous = log.rows[r - 1];
    const bool held = r >= 2 && row[rig_tick] == previous[rig_tick] && previous[rig_tick] == log.rows[r - 2][rig_tick];
    if (row[tick] - previous[tick] > 1 || row[rig_tick] - previous[rig_tick] >= 3 || held) last_stall = row[tick];
    disturbed[r] = row[tick] - last_stall <= static_cast<double>(resync_ticks);
  }
  return disturbed;
}

struct TwinRun {
  CommandResult rt;
  Csv log;
  double rms[4] = {0, 0, 0, 0};        // over every row
  double quiet_rms[4] = {0, 0, 0, 0};  // over the rows away from a stall (after_a_stall)
  std::size_t quiet_rows = 0;
};

class RigTwinLoop : public RigLoopback {
 protected:
  // A copy of tlip_udp.yaml with `twin_section` appended, time-outs widened for the shared
  // machine's stalls (rig_bicycle_test.cc).
  std::string twin_rig(const std::string& twin_section) {
    std::string text = file_text(private_rig("diagrams/rigs/tlip_udp.yaml"));
    widen_time_outs(text);
    const std::string rig = path("twin.yaml");
    std::ofstream(rig) << text << twin_section;
    return rig;
  }
  std::string plant_with_rotor(double jm) {
    std::string plant = file_text(source_path("diagrams/rigs/tlip_plant.yaml"));
    const std::string initial = "initial: [0.1370, -0.0015, -0.3517, 0.0]";
    plant.replace(plant.find(initial), initial.size(), initial + "\n    Jm: " + std::to_string(jm));
    const std::string file = path("plant_" + std::to_string(jm) + ".yaml");
    std::ofstream(file) << plant;
    return file;
  }
  // `resync_ticks`: the rig file's twin.resync in periods (0 for never).
  TwinRun run(const std::string& rig, const std::string& plant, double seconds, std::int64_t resync_ticks = 0) {
    TwinRun result;
    result.rt = run_against_emulator(source_path("diagrams/tlip_momentum.yaml"), rig, plant, seconds, seconds + 1.5,
                                     {"--twin"});
    result.log = read_csv(path("rt.csv"));
    const std::vector<char> disturbed = after_a_stall(result.log, resync_ticks);
    int residual[4];
    for (int i = 0; i < 4; ++i) residual[i] = result.log.column("twin.residual.plant.x[" + std::to_string(i) + "]");
    double squares[4] = {0, 0, 0, 0}, quiet_squares[4] = {0, 0, 0, 0};
    for (std::size_t r = 0; r < result.log.rows.size(); ++r) {
      result.quiet_rows += !disturbed[r];
      for (int i = 0; i < 4; ++i) {
        if (residual[i] < 0) continue;
        const double square = result.log.rows[r][residual[i]] * result.log.rows[r][residual[i]];
        squares[i] += square;
        if (!disturbed[r]) quiet_squares[i] += square;
      }
    }
    for (int i = 0; i < 4; ++i) {
      result.rms[i] = std::sqrt(squares[i] / std::max<double>(1, result.log.rows.size()));
      result.quiet_rms[i] = std::sqrt(quiet_squares[i] / std::max<double>(1, result.quiet_rows));
    }
    return result;
  }
  // The same, run again (up to kAttempts runs in all) while fewer than kQuietRows rows lie away
  // from a stall; the last run whatever its stalls. Not under AddressSanitizer, where the rotors
  // are not compared.
  static constexpr int kAttempts = 3;
  static constexpr std::size_t kQuietRows = 1500;  // three resync intervals
  TwinRun run_quietly(const std::string& rig, const std::string& plant, double seconds, std::int64_t resync_ticks) {
    for (int attempt = 1;; ++attempt) {
      TwinRun result = run(rig, plant, seconds, resync_ticks);
      if (result.rt.exit_code != 0 || result.quiet_rows >= kQuietRows || attempt == kAttempts || RIGFLOW_UNDER_ASAN)
        return result;
      std::cout << "attempt " << attempt << ": " << result.quiet_rows << " of " << result.log.rows.size()
                << " rows away from a stall; run again" << std::endl;
    }
  }
};

TEST_F(RigTwinLoop, TheTwinLogsModelledAndResidualAndSeesAHeavierRotor) {
  // The emulated firmware applies a command at its tick after the one it arrived in: one tick.
  const std::string rig = twin_rig("twin: {resync: 0.5 s, command_delay: 1}\n");
  constexpr std::int64_t kResyncTicks = 500;  // 0.5 s at tlip_udp.yaml's 1 ms
  const TwinRun same = run_quietly(rig, plant_with_rotor(0.015), 5, kResyncTicks);
  ASSERT_EQ(same.rt.exit_code, 0) << same.rt.err << same.rt.out;
  EXPECT_NE(same.rt.err.find(", the twin "), std::string::npos) << same.rt.err;  // its pre-flight
  EXPECT_NE(same.rt.out.find("twin: plant.x[2]: residual RMS "), std::string::npos) << same.rt.out;
  // Each tick's three values: measured (rig.sensor), modelled, and their difference.
  for (int i = 0; i < 4; ++i) {
    const std::string channel = "plant.x[" + std::to_string(i) + "]";
    const int measured = same.log.column("rig.sensor." + channel),
              modelled = same.log.column("twin.modelled." + channel),
              residual = same.log.column("twin.residual." + channel);
    ASSERT_GE(measured, 0);
    ASSERT_GE(modelled, 0);
    ASSERT_GE(residual, 0);
    for (const auto& row : same.log.rows) ASSERT_NEAR(row[residual], row[measured] - row[modelled], 1e-12);
  }
  const TwinRun heavier = run_quietly(rig, plant_with_rotor(0.018), 5, kResyncTicks);
  ASSERT_EQ(heavier.rt.exit_code, 0) << heavier.rt.err << heavier.rt.out;
  // Under AddressSanitizer the loop skips periods by the dozen, and after each the twin (one
  // step a tick) and the emulator (which integrates the gap) disagree until the next resync:
  // in one CI run the same rotor's theta1 residual was 4.2e-5 where an unloaded run gives 1e-6,
  // above a tenth of the heavier rotor's. The runs and the columns are checked there; the
  // comparison of the two rotors only where the loop keeps its rate.
  if (RIGFLOW_UNDER_ASAN) GTEST_SKIP() << "comparing the residuals needs the periods AddressSanitizer skips";
  // The same stalls hit this shared machine without it: in one CI run over every tick the same
  // rotor's residuals were 9.8e-6 and 2.3e-5 rad, a tenth of the heavier rotor's at 9.4e-5 and
  // 1.5e-4. The rotors are compared over the rows away from a stall (after_a_stall), and a run
  // needs three resync intervals of them. About a hundred times larger in quiet runs (docs/rig.md,
  // "The twin").
  for (const TwinRun* run : {&same, &heavier})
    ASSERT_GE(run->quiet_rows, kQuietRows)
        << "of " << run->log.rows.size() << " rows, too few lie away from a stall: the machine was too busy";
  for (int angle : {0, 2}) {
    std::cout << "theta" << (angle / 2 + 1) << " residual RMS away from a stall (" << same.quiet_rows << " and "
              << heavier.quiet_rows << " rows): the same rotor " << same.quiet_rms[angle] << ", 20 % heavier "
              << heavier.quiet_rms[angle] << "; over every row " << same.rms[angle] << " and " << heavier.rms[angle]
              << std::endl;
    EXPECT_GT(heavier.quiet_rms[angle], 10 * same.quiet_rms[angle]) << "state " << angle;
  }
}

TEST_F(RigTwinLoop, AStoppingAlarmPutsTheRigSafeAndExitsOne) {
  // A bound no real residual stays under: the first armed tick's residual raises it.
  const std::string rig =
      twin_rig("twin:\n  resync: never\n  alarms:\n    - {channel: theta1, above: 1e-12, for: 0 s, stop: true}\n");
  const TwinRun stopped = run(rig, plant_with_rotor(0.015), 3);
  EXPECT_EQ(stopped.rt.exit_code, 1) << stopped.rt.err;
  EXPECT_NE(stopped.rt.err.find("error: twin alarm: the residual of theta1 (plant.x[0]) stayed above 1e-12 for 0 ms; "
                                "actuators set to their safe values"),
            std::string::npos)
      << stopped.rt.err;
  ASSERT_FALSE(stopped.log.rows.empty());
  EXPECT_LT(stopped.log.rows.back()[stopped.log.column("tick")], 1000);  // long before the 3 s
}

// A plant too expensive for the period: a 200-state state_space (RK4: four 200 x 200 products a
// tick) behind a gain. The period is chosen from rt's own pre-flight figures so that the
// controller alone fits and the controller and the twin together do not; both times are printed.
TEST_F(RigTwinLoop, ThePreflightRefusesATwinTooSlowForThePeriod) {
  constexpr int kStates = 200;
  std::string a = "[", b = "[", c = "[[";
  for (int i = 0; i < kStates; ++i) {
    a += std::string(i ? ", " : "") + "[";
    for (int j = 0; j < kStates; ++j) a += std::string(j ? ", " : "") + (i == j ? "-1" : j == i + 1 ? "0.5" : "0");
    a += "]";
    b += std::string(i ? ", " : "") + "[1]";
    c += std::string(i ? ", " : "") + (i == 0 ? "1" : "0");
  }
  a += "]";
  b += "]";
  c += "]]";
  const std::string diagram = path("heavy.yaml");
  std::ofstream(diagram) << "rigflow: 1\nname: heavy_plant\nblocks:\n  plant: {type: state_space, A: " << a
                         << ", B: " << b << ", C: " << c
                         << "}\n  controller: {type: gain, k: -1}\nwires: [plant.out -> controller.in, "
                            "controller.out -> plant.in]\n";
  const int port = 20000 + static_cast<int>(getpid() % 20000) * 2;  // private_rig's: this process's own
  const std::string rig = path("heavy.rig.yaml");
  std::ofstream(rig) << "rigflow_rig: 1\ntransport: {type: udp, address: 127.0.0.1, port: " << port
                     << ", host_port: " << port + 1
                     << "}\nperiod: 1 s\nreplaces: [plant]\nsensors:\n  - {channel: 0, port: \"plant.out[0]\", "
                        "scale: 1e-6}\nactuators:\n  - {channel: 0, port: plant.in, scale: 1e-4, limits: [-1, 1], "
                        "safe: 0}\nwatchdog: 2 s\n";
  // No emulator: rt reports its pre-flight, then gives up waiting for the rig.
  const CommandResult probe = run_rigflow("rt " + diagram + " --rig " + rig + " --twin --connect-timeout 0.01");
  std::smatch times;
  ASSERT_TRUE(std::regex_search(probe.err, times,
                                std::regex("worst compute ([0-9.]+) us at a period of [0-9.e+]+ us, "
                                           "the twin ([0-9.]+) us more")))
      << probe.err;
  const double controller = std::stod(times[1].str()), twin = std::stod(times[2].str());
  ASSERT_GT(twin, 4 * controller) << probe.err;
  const double period_us = (controller + twin / 2) / 0.8;  // the budget is 80 % of the period
  const CommandResult refused =
      run_rigflow("rt " + diagram + " --rig " + rig + " --twin --connect-timeout 0.01 --period " +
                  std::to_string(period_us * 1e-6));
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("error: --twin: the controller's worst tick takes "), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find(" us and the twin's "), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("Run without --twin, or with a longer --period"), std::string::npos) << refused.err;
  // Without the twin the same period is accepted (and rt then waits for the rig, in vain).
  const CommandResult alone = run_rigflow("rt " + diagram + " --rig " + rig + " --connect-timeout 0.01 --period " +
                                          std::to_string(period_us * 1e-6));
  EXPECT_NE(alone.err.find("waiting for the rig"), std::string::npos) << alone.err;
}

}  // namespace rig_twin_loop_test
}  // namespace rigflow::testing
