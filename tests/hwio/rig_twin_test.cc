// hwio/rig_twin (`rigflow rt --twin`) in one process, tick by tick as the host link calls it,
// for the pendulum of paper 000 on diagrams/rigs/tlip_udp.yaml (every state on a channel).
// The reference is a second method: the offline simulator running the plant alone, driven by a
// zero-order-held sine, with RK4 at the rig's period. Fed that run's held input as the applied
// commands, the twin must reproduce that run's states; fed a run of a plant whose rotor inertia
// is 20 % larger, its residuals show the difference, and resynchronising bounds them.
#include "hwio/rig_twin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "framework/loader.h"
#include "hwio/register.h"
#include "hwio/rig_binding.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace rig_twin_test {

using testing::source_path;

const std::string kController = "diagrams/tlip_momentum.yaml";

RigSpec rig_with_twin(const std::string& twin_section) {
  return load_rig_text(testing::file_text(source_path("diagrams/rigs/tlip_udp.yaml")) + twin_section, "twin.rig.yaml");
}

std::unique_ptr<RigTwin> make_twin(const RigSpec& rig, double period = 1e-3) {
  Diagram diagram = build_diagram(load_diagram_file(source_path(kController)), standard_and_hwio_registry());
  CompileOptions compile;
  compile.replaced_blocks = twin_replaced_blocks(rig, diagram, kController);
  return std::make_unique<RigTwin>(rig, std::make_unique<CompiledDiagram>(std::move(diagram), compile), period);
}

// The plant alone under a held sine, logged every 1 ms: rows of [t, x0..x3, V].
std::vector<std::vector<double>> reference_run(double rotor_inertia_factor, double seconds) {
  char jm[32];
  std::snprintf(jm, sizeof jm, "%.17g", 0.015 * rotor_inertia_factor);  // tlip's default Jm (docs/blocks.md)
  const std::string text = std::string("rigflow: 1\nname: twin_reference\nblocks:\n") +
                           "  drive: {type: sine, amplitude: 0.5, frequency: 3}\n"
                           "  held: {type: zero_order_hold, period: 1 ms}\n"
                           // tlip_momentum.yaml's plant and initial state (Table 2's first row)
                           "  plant: {type: tlip, initial: [0.1370, -0.0015, -0.3517, 0.0], Jm: " +
                           jm + "}\nwires: [drive.out -> held.in, held.out -> plant.V]\nlog: [plant.x, held.out]\n" +
                           "simulation: {t_end: " + std::to_string(seconds) +
                           ", dt_out: 1 ms, solver: {method: rk4, step: 1 ms}}\n";
  const ResultTable table = testing::simulate_text(text);
  std::vector<std::vector<double>> rows;
  for (int r = 0; r < table.rows(); ++r) {
    std::vector<double> row = {table.times()[r]};
    for (int c = 0; c < 5; ++c) row.push_back(table.value(r, c));
    rows.push_back(row);
  }
  return rows;
}

struct Residuals {
  double rms[4] = {0, 0, 0, 0};
  bool stopped = false;
  std::int64_t stopped_at = -1;
};

// Steps the twin through `rows` as the host would: measured = the run's state (+ `offset` on
// theta2 from tick `offset_from`), applied = the run's held input.
Residuals run_twin(RigTwin& twin, const std::vector<std::vector<double>>& rows, double offset = 0,
                   std::int64_t offset_from = 0, bool armed = true) {
  Residuals result;
  double squares[4] = {0, 0, 0, 0};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    double measured[4] = {rows[k][1], rows[k][2], rows[k][3], rows[k][4]};
    if (static_cast<std::int64_t>(k) >= offset_from) measured[2] += offset;
    const double applied[1] = {rows[k][5]};
    if (!twin.step(static_cast<std::int64_t>(k), measured, applied, armed)) {
      result.stopped = true;
      result.stopped_at = static_cast<std::int64_t>(k);
      break;
    }
    for (int i = 0; i < 4; ++i) squares[i] += twin.residuals()[i] * twin.residuals()[i];
  }
  for (int i = 0; i < 4; ++i) result.rms[i] = std::sqrt(squares[i] / static_cast<double>(rows.size()));
  return result;
}

TEST(RigTwin, ReproducesTheOfflineFixedStepRunOfItsPlant) {
  const RigSpec rig = rig_with_twin("twin: {resync: never}\n");
  auto twin = make_twin(rig);
  const auto rows = reference_run(1.0, 0.5);
  ASSERT_EQ(rows.size(), 501u);
  const Residuals residuals = run_twin(*twin, rows);
  EXPECT_FALSE(residuals.stopped);
  // The pendulum moves (theta1' reaches 0.4 rad/s), and the twin follows it exactly.
  double largest = 0;
  for (const auto& row : rows) largest = std::max(largest, std::abs(row[2]));
  EXPECT_GT(largest, 0.1);
  for (int i = 0; i < 4; ++i) EXPECT_LT(residuals.rms[i], 1e-10) << "state " << i;
  const std::vector<std::string> columns = twin->log_columns();
  ASSERT_EQ(columns.size(), 8u);
  EXPECT_EQ(columns[0], "twin.modelled.plant.x[0]");
  EXPECT_EQ(columns[7], "twin.residual.plant.x[3]");
}

TEST(RigTwin, ACommandDelayActsOnEachCommandThatManyTicksLater) {
  // Sent one tick ahead of when the reference run held it: with command_delay 1 the model acts on
  // each at the reference's tick, and reproduces the run; without it, it is a tick early.
  auto rows = reference_run(1.0, 0.5);
  std::vector<std::vector<double>> early = rows;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) early[k][5] = rows[k + 1][5];
  const RigSpec delayed_rig = rig_with_twin("twin: {command_delay: 1}\n");
  EXPECT_EQ(delayed_rig.twin.command_delay, 1);
  const Residuals delayed = run_twin(*make_twin(delayed_rig), early);
  const RigSpec prompt_rig = rig_with_twin("twin: {command_delay: 0}\n");
  const Residuals prompt = run_twin(*make_twin(prompt_rig), early);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(delayed.rms[i], 1e-10) << "state " << i;
    EXPECT_GT(prompt.rms[i], 1e-6) << "state " << i;
  }
}

TEST(RigTwin, AHeavierRotorShowsInTheResidualsAndResynchronisingBoundsThem) {
  const auto heavier = reference_run(1.2, 1.0);
  const RigSpec free_rig = rig_with_twin("twin: {resync: never}\n");
  const RigSpec resynced_rig = rig_with_twin("twin: {resync: 20 ms}\n");
  const Residuals free_running = run_twin(*make_twin(free_rig), heavier);
  const Residuals resynced = run_twin(*make_twin(resynced_rig), heavier);
  for (int i = 0; i < 4; ++i)
    std::printf("state %d residual RMS: free %g, resynchronised every 20 ms %g\n", i, free_running.rms[i],
                resynced.rms[i]);
  // The model error is seen in the rates at once (the heavier rotor accelerates the waist less) ...
  EXPECT_GT(free_running.rms[3], 1e-3);
  // ... and accumulates in the angles of the unstable pendulum unless the twin is put back on
  // the measured state.
  for (int angle : {0, 2}) EXPECT_LT(resynced.rms[angle], free_running.rms[angle] / 5) << "state " << angle;
  const std::string report = make_twin(free_rig)->report();
  EXPECT_NE(report.find("twin: plant.x[3]: residual RMS"), std::string::npos) << report;
}

TEST(RigTwin, AStoppingAlarmStopsWhenItsResidualHasStayedAboveForItsTime) {
  const RigSpec rig = rig_with_twin("twin:\n  resync: never\n  alarms:\n    - {channel: theta2, above: 0.05, for: 10 ms, stop: true}\n");
  auto twin = make_twin(rig);
  const Residuals result = run_twin(*twin, reference_run(1.0, 0.5), 0.1, 100);
  ASSERT_TRUE(result.stopped);
  EXPECT_EQ(result.stopped_at, 110);  // above from tick 100: 10 ms later
  EXPECT_STREQ(twin->stop_message(), "twin alarm: the residual of theta2 (plant.x[2]) stayed above 0.05 for 10 ms");
  EXPECT_EQ(twin->take_warning(), nullptr);  // a stop is not also a warning
}

TEST(RigTwin, AlarmsWaitForArming) {
  // Before arming a hand may hold the rig where the unpowered model falls.
  const RigSpec rig = rig_with_twin("twin:\n  alarms:\n    - {channel: theta2, above: 0.05, for: 10 ms, stop: true}\n");
  auto twin = make_twin(rig);
  const Residuals result = run_twin(*twin, reference_run(1.0, 0.3), 0.1, 100, /*armed=*/false);
  EXPECT_FALSE(result.stopped);
  EXPECT_NEAR(twin->residuals()[2], 0.1, 1e-9);  // the residual is still computed
}

TEST(RigTwin, AWarningAlarmWarnsOnceAndDoesNotStop) {
  const RigSpec rig = rig_with_twin("twin:\n  alarms:\n    - {channel: theta2, above: 0.05, for: 10 ms}\n");
  auto twin = make_twin(rig);
  EXPECT_EQ(twin->take_warning(), nullptr);
  const Residuals result = run_twin(*twin, reference_run(1.0, 0.3), 0.1, 100);
  EXPECT_FALSE(result.stopped);
  const char* warning = twin->take_warning();
  ASSERT_NE(warning, nullptr);
  EXPECT_STREQ(warning, "twin alarm: the residual of theta2 (plant.x[2]) stayed above 0.05 for 10 ms");
  EXPECT_EQ(twin->take_warning(), nullptr);
}

TEST(RigTwin, ResynchronisingAPlantWhoseStateIsNotStreamedIsAPlacedError) {
  // tlip_real_sensors.yaml streams only the encoder and the gyro: the plant's four states are
  // not on its channels. The 'resync' value is on the appended line's column 11.
  const std::string path = "diagrams/rigs/tlip_real_sensors.yaml";
  const std::string text = testing::file_text(source_path(path));
  const int line = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 2;
  const RigSpec rig = load_rig_text(text + "twin:\n  resync: 0.5 s\n", "real.rig.yaml");
  Diagram diagram =
      build_diagram(load_diagram_file(source_path("diagrams/tlip_estimated.yaml")), standard_and_hwio_registry());
  CompileOptions compile;
  compile.replaced_blocks = twin_replaced_blocks(rig, diagram, path);
  try {
    RigTwin twin(rig, std::make_unique<CompiledDiagram>(std::move(diagram), compile), 1e-3);
    FAIL() << "accepted";
  } catch (const UserError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("real.rig.yaml:" + std::to_string(line) + ":11: error: 'resync' puts the twin on the "
                            "measured state, but the state is not fully measured: no sensor channel carries plant.x[0]",
                            0),
              0u)
        << message;
    EXPECT_NE(message.find("plant.x[3] (use 'resync: never')"), std::string::npos) << message;
  }
}

}  // namespace rig_twin_test
}  // namespace rigflow::hwio
