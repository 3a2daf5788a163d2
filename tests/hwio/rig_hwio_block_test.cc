// An hwio block on the rig: the rig file replaces the rate_gyro_input block, and its gyro
// channel, carrying the ADC's counts, becomes the block's output (docs/rig.md, "hwio blocks
// on the rig"). The emulator models the gyro with the same block offline (saturation and
// 12-bit quantisation), so the controller must see quantised rates: each logged gyro.out on
// the host is a whole number of counts, equals the value the channel delivered on that tick,
// and the pendulum stays balanced. The emulator's plant diagram has a discrete block (its gyro)
// and a replaced one (the motor command): its input must be the host's command at every tick.
#include <cmath>
#include <string>

#include "tests/hwio/loopback_support.h"

namespace rigflow::testing {
namespace {

TEST_F(RigLoopback, ReplacedGyroBlockTakesItsOutputFromTheRigChannel) {
  const std::string rig = private_rig("tests/hwio/rigs/tlip_gyro_rig.yaml");
  const pid_t emulator = spawn_rigflow({"rig-emulator", "--rig", rig, "--plant",
                                        source_path("tests/hwio/rigs/tlip_gyro_plant.yaml"), "--duration", "3.5",
                                        "--log", path("plant.csv")},
                                       path("emulator.out"));
  CommandResult rt = run_rigflow("rt " + source_path("tests/hwio/rigs/tlip_gyro_host.yaml") + " --rig " + rig +
                                 " --duration 2 --log " + path("rt.csv"));
  EXPECT_EQ(wait_exit(emulator), 0) << file_text(path("emulator.out.err"));
  ASSERT_EQ(rt.exit_code, 0) << rt.err << rt.out;
  const Csv log = read_csv(path("rt.csv"));
  // Most of the 2 s ran, counted by tick number: a stall of a loaded machine is an overrun whose
  // skipped periods leave no rows (1425 rows of 2000 ticks were seen beside a build).
  expect_complete_log(rt.out, log);
  ASSERT_GT(log.rows.back()[log.column("tick")], 1500);
  const int used = log.column("gyro.out[0]"), received = log.column("rig.sensor.gyro.out[0]");
  ASSERT_GE(used, 0);
  ASSERT_GE(received, 0);
  const double count = 100 * M_PI / 180 / 2048;
  long nonzero = 0;
  for (const auto& row : log.rows) {
    ASSERT_EQ(row[used], row[received]);
    const double counts = row[used] / count;
    ASSERT_NEAR(counts, std::round(counts), 1e-6) << row[used];
    nonzero += counts != 0;
  }
  EXPECT_GT(nonzero, 100);  // the rate moved: the check above is not about zeros only
  const Csv plant = read_csv(path("plant.csv"));
  const int theta1 = plant.column("plant.x[0]"), armed = plant.column("firmware.armed");
  const int motor = plant.column("motor.out[0]");  // the replaced command source: the host's voltage
  ASSERT_GE(motor, 0);
  double worst = 0;
  long armed_rows = 0, commanded = 0;
  for (const auto& row : plant.rows) {
    if (row[armed] == 0) continue;
    worst = std::max(worst, std::abs(row[theta1]));
    ++armed_rows;
    commanded += row[motor] != 0;
  }
  // The plant's input is the host's command on (nearly) every armed tick; a sample hit of the
  // gyro once reset it to the replaced constant's 0 on all of them.
  EXPECT_GT(commanded, armed_rows * 9 / 10) << commanded << " of " << armed_rows;
  EXPECT_LT(worst, 0.6) << "the pendulum fell";
}

}  // namespace
}  // namespace rigflow::testing
