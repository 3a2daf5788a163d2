// bicycle_whipple's `lean_stop`: a bicycle left to itself below its stable speed capsizes, and
// with the stop it lands on its side where the same bicycle without one crosses |lean| = stop,
// then lies there, every rate zero, its contact points still.
#include <cmath>
#include <string>

#include "framework/simulator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace bicycle_fall_test {

// 2 m/s is below the benchmark bicycle's self-stable range (about 4.3 to 6.0 m/s, Meijaard et
// al. 2007), so it capsizes within a few seconds.
std::string capsizing_bicycle(const std::string& extra,
                              const std::string& solver = ", solver: {rtol: 1e-10, atol: 1e-12}") {
  return "rigflow: 1\nname: capsize\nblocks:\n  zero: {type: constant, value: 0}\n"
         "  bike: {type: bicycle_whipple, speed: 2, lean: 0.05" +
         extra +
         "}\nwires:\n  - zero.out -> bike.lean_torque\n  - zero.out -> bike.steer_torque\n"
         "  - zero.out -> bike.drive_torque\nlog: [bike.lean, bike.lean_rate, bike.steer_rate, bike.rear_wheel_rate, "
         "bike.rear_contact]\nsimulation: {t_end: 2.5, dt_out: 0.001" +
         solver + "}\n";
}

TEST(BicycleFall, LandsOnItsSideWhereTheBicycleWithoutAStopCrossesItAndLiesStill) {
  const double stop = 1.0;
  // Without the stop the lean runs on past 1 rad, and soon after the model leaves its domain and
  // the run fails; the rows before the failure are kept, and the first output past the stop,
  // interpolated, is where the stop must act.
  const auto free_bicycle = compile_text(capsizing_bicycle(""));
  ResultTable free;
  try {
    Simulator(*free_bicycle, free_bicycle->diagram().simulation).run(free);
  } catch (const std::exception&) {
  }
  const std::vector<double> free_lean = free.series("bike.lean[0]");
  double crossing = -1;
  for (size_t r = 1; r < free_lean.size() && crossing < 0; ++r)
    if (std::abs(free_lean[r]) >= stop) {
      const double a = std::abs(free_lean[r - 1]), b = std::abs(free_lean[r]);
      crossing = free.times()[r - 1] + (stop - a) / (b - a) * (free.times()[r] - free.times()[r - 1]);
    }
  ASSERT_GT(crossing, 0) << "the free bicycle must capsize within the run";

  const SimulationRun run =
      simulate_with_events(*compile_text(capsizing_bicycle(", lean_stop: " + std::to_string(stop))));
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_NEAR(run.events[0], crossing, 1e-4);
  const ResultTable& table = run.table;
  const int lean = table.column("bike.lean[0]"), contact = table.column("bike.rear_contact[0]");
  int first_after = -1;
  for (int r = 0; r < table.rows(); ++r) {
    if (table.times()[r] <= run.events[0]) {
      EXPECT_NEAR(table.value(r, lean), free_lean[r], 1e-6) << "before the fall the stop changes nothing";
      continue;
    }
    if (first_after < 0) first_after = r;
    ASSERT_EQ(std::abs(table.value(r, lean)), stop) << "t = " << table.times()[r];
    for (const char* rate : {"bike.lean_rate[0]", "bike.steer_rate[0]", "bike.rear_wheel_rate[0]"})
      ASSERT_EQ(table.value(r, table.column(rate)), 0.0) << rate << " at t = " << table.times()[r];
    EXPECT_EQ(table.value(r, contact), table.value(first_after, contact));
    EXPECT_EQ(table.value(r, contact + 1), table.value(first_after, contact + 1));
  }
  ASSERT_GT(first_after, 0);
}

// The fixed-step path (the rig emulator's) puts it on the ground at the end of the step that
// passes the stop.
TEST(BicycleFall, FixedStepLandsItAtTheEndOfTheStepThatPassesTheStop) {
  const ResultTable table = simulate_text(capsizing_bicycle(", lean_stop: 1.0", ", solver: {method: rk4, step: 1e-3}"));
  const std::vector<double> lean = table.series("bike.lean[0]");
  bool fallen = false;
  for (double value : lean) {
    ASSERT_LE(std::abs(value), 1.0);
    fallen = fallen || std::abs(value) == 1.0;
    if (fallen) {
      ASSERT_EQ(std::abs(value), 1.0) << "it stays on the ground";
    }
  }
  EXPECT_TRUE(fallen);
}

TEST(BicycleFall, StopsOutsideTheLeansRangeOrAStartOnTheGroundArePlacedErrors) {
  const std::string outside = load_error(capsizing_bicycle(", lean_stop: 2"));
  EXPECT_NE(outside.find("test.yaml:5:"), std::string::npos) << outside;
  EXPECT_NE(outside.find("'lean_stop' must lie within (0, pi/2) rad"), std::string::npos) << outside;
  EXPECT_NE(load_error(capsizing_bicycle(", lean_stop: 0")).find("'lean_stop' must lie within"), std::string::npos);
  const std::string on_ground = load_error(capsizing_bicycle(", lean_stop: 0.04"));
  EXPECT_EQ(on_ground.rfind("test.yaml:5:49: error: block 'bike': the initial lean lies on or beyond 'lean_stop'", 0),
            0u)
      << on_ground;
}

}  // namespace bicycle_fall_test
}  // namespace rigflow::testing
