// propeller_thrust against the analytic first-order lag of the propeller speed and its
// steady state.
#include <cmath>

#include "blocks/actuators/propeller_thrust.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

std::string diagram(double command, const std::string& options, double t_end) {
  return "rigflow: 1\nname: propeller\nblocks:\n  c: {type: constant, value: " + std::to_string(command) +
         "}\n  p: {type: propeller_thrust" + options + "}\nwires:\n  - c.out -> p.command\n"
         "log: [p.thrust, p.lean_torque, p.speed, p.power]\nsimulation:\n  t_end: " + std::to_string(t_end) +
         "\n  dt_out: 0.01\n  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}\n";
}

TEST(PropellerThrust, SpeedFollowsTheAnalyticFirstOrderLag) {
  const double k_t = 6.54e-5, tau = 0.05, arm = 1.0, command = 12.0;
  ResultTable table = simulate_text(diagram(command, "", 0.5));
  const double target = std::sqrt(command / k_t);
  ASSERT_GT(table.rows(), 40);
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const double speed = target * (1.0 - std::exp(-t / tau));
    EXPECT_NEAR(table.value(r, table.column("p.speed[0]")), speed, 1e-6 * target) << t;
    EXPECT_NEAR(table.value(r, table.column("p.thrust[0]")), k_t * speed * speed, 1e-6 * command) << t;
    EXPECT_NEAR(table.value(r, table.column("p.lean_torque[0]")), arm * k_t * speed * speed, 1e-6 * command) << t;
  }
}

TEST(PropellerThrust, SteadyStateMatchesCommandAndPowerEstimate) {
  ResultTable table = simulate_text(diagram(-8.0, ", arm: 0.8, efficiency: 0.5", 2.0));
  const int last = table.rows() - 1;
  const double speed = -std::sqrt(8.0 / 6.54e-5);
  EXPECT_NEAR(table.value(last, table.column("p.thrust[0]")), -8.0, 1e-8);
  EXPECT_NEAR(table.value(last, table.column("p.lean_torque[0]")), -6.4, 1e-8);
  EXPECT_NEAR(table.value(last, table.column("p.speed[0]")), speed, 1e-7);
  EXPECT_NEAR(table.value(last, table.column("p.power[0]")), 1.59e-6 * std::pow(-speed, 3) / 0.5, 1e-6);
}

TEST(PropellerThrust, LimitsThrustAndHonoursIrreversibility) {
  ResultTable limited = simulate_text(diagram(100.0, "", 2.0));
  EXPECT_NEAR(limited.series("p.thrust[0]").back(), 30.0, 1e-8);
  ResultTable one_way = simulate_text(diagram(-5.0, ", reversible: false", 1.0));
  for (double thrust : one_way.series("p.thrust[0]")) EXPECT_GE(thrust, 0.0);
  EXPECT_NEAR(one_way.series("p.thrust[0]").back(), 0.0, 1e-12);
}

TEST(PropellerThrust, TorqueCommandIsDividedByTheArm) {
  ResultTable table = simulate_text(diagram(5.0, ", command: torque, arm: 0.5", 2.0));
  EXPECT_NEAR(table.series("p.lean_torque[0]").back(), 5.0, 1e-8);
  EXPECT_NEAR(table.series("p.thrust[0]").back(), 10.0, 1e-8);
}

TEST(PropellerThrust, RejectsBadParameters) {
  EXPECT_NE(load_error("rigflow: 1\nname: x\nblocks:\n  p: {type: propeller_thrust, time_constant: 0}\n"), "");
  EXPECT_NE(load_error("rigflow: 1\nname: x\nblocks:\n  p: {type: propeller_thrust, command: speed}\n"), "");
}

}  // namespace
}  // namespace rigflow::testing
