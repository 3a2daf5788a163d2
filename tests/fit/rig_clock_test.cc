// fit/rig_clock.h: an rt log put back on the rig's ticks by the sensor frames' sequence numbers.
// The log below is written by hand: the host re-reads frame 65535 (two host ticks before the
// next frame arrived), misses frame 1 (two frames between two host ticks), and the 16-bit
// sequence wraps from 65535 to 0.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "framework/fit/rig_clock.h"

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

}  // namespace rig_clock_test
}  // namespace rigflow::testing
