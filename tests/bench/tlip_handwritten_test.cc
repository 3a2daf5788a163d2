// The hand-written pendulum program of bench/tlip_bench.cc (bench/tlip_handwritten.h, its own
// equations from the paper) against rigflow running diagrams/tlip_momentum.yaml: the two must
// give the same trajectory. This is an independent check of the tlip block, the saturation's
// events and the LQR's trim, and it keeps the benchmark honest (not timed here).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bench/tlip_problem.h"
#include "framework/simulator.h"

namespace {

struct Compared {
  double largest_difference = 0;
  long rigflow_events = 0, handwritten_events = 0;
  int rows = 0;
  double peak_rate = 0;
};

Compared compare(const std::map<std::string, std::string>& overrides, double t_end, double dt_out) {
  const tlip_handwritten::Setup s = tlip_handwritten::load_setup(
      std::string(RIGFLOW_SOURCE_DIR) + "/diagrams/tlip_momentum.yaml", overrides, t_end, dt_out, 1e-10, 1e-12);
  rigflow::Simulator simulator(*s.compiled, s.compiled->diagram().simulation);
  rigflow::ResultTable table;
  simulator.run(table);
  const tlip_handwritten::Trajectory theirs = tlip_handwritten::simulate(s.problem);
  Compared c;
  c.rows = table.rows();
  c.rigflow_events = simulator.statistics().events;
  c.handwritten_events = theirs.events;
  EXPECT_EQ(table.rows(), static_cast<int>(theirs.times.size()));
  const char* labels[7] = {"plant.x[0]",  "plant.x[1]",      "plant.x[2]",
                           "plant.x[3]",  "gyro.out[0]",     "controller.u[0]",
                           "plant.center_of_mass_angle[0]"};
  for (int i = 0; i < 7; ++i) {
    const int column = table.column(labels[i]);
    EXPECT_GE(column, 0) << labels[i];
    if (column < 0) continue;
    for (int r = 0; r < std::min(c.rows, static_cast<int>(theirs.times.size())); ++r) {
      EXPECT_NEAR(table.times()[r], theirs.times[r], 1e-12);
      // Relative to 1 for the state and angles, to the voltage's scale for u.
      const double scale = i == 5 ? std::max(1.0, std::abs(theirs.rows[r][i])) : 1.0;
      c.largest_difference =
          std::max(c.largest_difference, std::abs(table.value(r, column) - theirs.rows[r][i]) / scale);
    }
  }
  for (const auto& row : theirs.rows) c.peak_rate = std::max(c.peak_rate, std::abs(row[1]));
  return c;
}

TEST(TlipHandwritten, TrimAgreesWithTheLqrBlocksNumericalTrim) {
  const tlip_handwritten::Setup s = tlip_handwritten::load_setup(
      std::string(RIGFLOW_SOURCE_DIR) + "/diagrams/tlip_momentum.yaml", {}, 1.0, 0.0, 1e-8, 1e-11);
  const tlip_handwritten::Loop loop(s.problem);
  const rigflow::Diagram& d = s.compiled->diagram();
  const auto* lqr = dynamic_cast<const rigflow::StateFeedbackDesign*>(d.design(d.block_index("controller")));
  ASSERT_NE(lqr, nullptr);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(loop.equilibrium()[i], lqr->x0[i], 1e-9) << i;
  EXPECT_NEAR(loop.trim_voltage(), lqr->u0[0], 1e-9);
}

// Table 2's first initial state, balanced for 10 s; the gyro never saturates.
TEST(TlipHandwritten, SameTrajectoryFromTable2) {
  const Compared c = compare({}, 10.0, 0.01);
  EXPECT_EQ(c.rows, 1001);
  EXPECT_EQ(c.rigflow_events, 0);
  EXPECT_EQ(c.handwritten_events, 0);
  EXPECT_GT(c.peak_rate, 0.005);  // the state moves (peak 0.0078 rad/s), far above the tolerance
  EXPECT_LT(c.largest_difference, 1e-7);
}

// A push of +0.2 rad/s: the controller swings the waist, theta1' passes the gyro's -100 deg/s
// at about 19.5 ms and the loop, blind to the rate, starts to diverge; up to 22 ms both
// programs must agree, with the one event located the same.
TEST(TlipHandwritten, SameTrajectoryThroughAGyroSaturation) {
  const Compared c = compare({{"plant.initial", "[0.135607, 0.2, -20 deg, 0]"}}, 0.022, 0.001);
  EXPECT_EQ(c.rigflow_events, 1);
  EXPECT_EQ(c.handwritten_events, 1);
  EXPECT_GT(c.peak_rate, 1.9);  // past the range (1.745 rad/s)
  EXPECT_LT(c.largest_difference, 1e-7);
}

}  // namespace
