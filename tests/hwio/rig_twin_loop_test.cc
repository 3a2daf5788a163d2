// `rigflow rt --twin` with real processes on 127.0.0.1: the pendulum's controller
// (diagrams/tlip_momentum.yaml) against the rig emulator, with the twin simulating the plant
// beside the rig. Against the same plant the residuals stay small; against a plant whose rotor
// is 20 % heavier than the diagram's (Jm 0.018 instead of tlip's 0.015) they are more than ten
// times larger. A stopping
// alarm puts the rig in its safe state and ends rt with status 1. (The twin's arithmetic against
// the offline simulator, and its alarms tick by tick: rig_twin_test.cc.)
#include <cmath>
#include <regex>
#include <string>

#include "tests/hwio/loopback_support.h"
#include "tests/support/sanitizers.h"

namespace rigflow::testing {
namespace rig_twin_loop_test {

struct TwinRun {
  CommandResult rt;
  Csv log;
  double rms[4] = {0, 0, 0, 0};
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
  TwinRun run(const std::string& rig, const std::string& plant, double seconds) {
    TwinRun result;
    result.rt = run_against_emulator(source_path("diagrams/tlip_momentum.yaml"), rig, plant, seconds, seconds + 1.5,
                                     {"--twin"});
    result.log = read_csv(path("rt.csv"));
    std::vector<double> squares(4, 0.0);
    for (const auto& row : result.log.rows)
      for (int i = 0; i < 4; ++i) {
        const int column = result.log.column("twin.residual.plant.x[" + std::to_string(i) + "]");
        if (column >= 0) squares[i] += row[column] * row[column];
      }
    for (int i = 0; i < 4; ++i) result.rms[i] = std::sqrt(squares[i] / std::max<double>(1, result.log.rows.size()));
    return result;
  }
};

TEST_F(RigTwinLoop, TheTwinLogsModelledAndResidualAndSeesAHeavierRotor) {
  // The emulated firmware applies a command at its tick after the one it arrived in: one tick.
  const std::string rig = twin_rig("twin: {resync: 0.5 s, command_delay: 1}\n");
  const TwinRun same = run(rig, plant_with_rotor(0.015), 3);
  ASSERT_EQ(same.rt.exit_code, 0) << same.rt.err << same.rt.out;
  EXPECT_NE(same.rt.err.find(", the twin "), std::string::npos) << same.rt.err;  // its pre-flight
  EXPECT_NE(same.rt.out.find("twin: plant.x[2]: residual RMS "), std::string::npos) << same.rt.out;
  // Each tick's three values: measured (rig.sensor), modelled, and their difference.
  for (int i = 0; i < 4; ++i) {
    const std::string channel = "plant.x[" + std::to_string(i) + "]";
    const int measured = same.log.column("rig.sensor." + channel), modelled = same.log.column("twin.modelled." + channel),
              residual = same.log.column("twin.residual." + channel);
    ASSERT_GE(measured, 0);
    ASSERT_GE(modelled, 0);
    ASSERT_GE(residual, 0);
    for (const auto& row : same.log.rows) ASSERT_NEAR(row[residual], row[measured] - row[modelled], 1e-12);
  }
  const TwinRun heavier = run(rig, plant_with_rotor(0.018), 3);
  ASSERT_EQ(heavier.rt.exit_code, 0) << heavier.rt.err << heavier.rt.out;
  // Under AddressSanitizer the loop skips periods by the dozen, and after each the twin (one
  // step a tick) and the emulator (which integrates the gap) disagree until the next resync:
  // in one CI run the same rotor's theta1 residual was 4.2e-5 where an unloaded run gives 1e-6,
  // above a tenth of the heavier rotor's. The runs and the columns are checked there; the
  // comparison of the two rotors only where the loop keeps its rate.
  if (RIGFLOW_UNDER_ASAN) GTEST_SKIP() << "comparing the residuals needs the periods AddressSanitizer skips";
  // About a hundred times larger in unloaded runs (docs/rig.md, "The twin").
  for (int angle : {0, 2}) {
    std::cout << "theta" << (angle / 2 + 1) << " residual RMS: the same rotor " << same.rms[angle]
              << ", 20 % heavier " << heavier.rms[angle] << std::endl;
    EXPECT_GT(heavier.rms[angle], 10 * same.rms[angle]) << "state " << angle;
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
  ASSERT_TRUE(std::regex_search(probe.err, times, std::regex("worst compute ([0-9.]+) us at a period of [0-9.e+]+ us, "
                                                             "the twin ([0-9.]+) us more")))
      << probe.err;
  const double controller = std::stod(times[1].str()), twin = std::stod(times[2].str());
  ASSERT_GT(twin, 4 * controller) << probe.err;
  const double period_us = (controller + twin / 2) / 0.8;  // the budget is 80 % of the period
  const CommandResult refused = run_rigflow("rt " + diagram + " --rig " + rig + " --twin --connect-timeout 0.01 --period " +
                                            std::to_string(period_us * 1e-6));
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("error: --twin: the controller's worst tick takes "), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find(" us and the twin's "), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("Run without --twin, or with a longer --period"), std::string::npos) << refused.err;
  // Without the twin the same period is accepted (and rt then waits for the rig, in vain).
  const CommandResult alone =
      run_rigflow("rt " + diagram + " --rig " + rig + " --connect-timeout 0.01 --period " + std::to_string(period_us * 1e-6));
  EXPECT_NE(alone.err.find("waiting for the rig"), std::string::npos) << alone.err;
}

}  // namespace rig_twin_loop_test
}  // namespace rigflow::testing
