// diagrams/bicycle_route.yaml, paper 002's future work: straight -> R = 5 m turn -> straight,
// a switch_supervisor choosing between LQ regulators designed at straight running and at the
// turn's optimal posture, and a bumpless_transfer between them. Checked: both switches happen
// where the route says (10 m along, after half a circle), the bicycle stays up throughout and
// follows the turn's optimal posture (recomputed here by control::optimal_posture_turn), and
// the commanded torque does not jump at a switch, measured by running the diagram to just
// before and just after each switch instant; with the transfer switched off
// (transfer_time = 0) the same measurement finds jumps of tens of N m, so the check can fail.
#include <cmath>
#include <cstdio>

#include "blocks/plants/bicycle_whipple.h"
#include "framework/control/steady_turn.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

constexpr double kDegree = M_PI / 180;
// The stated bound on the commanded torque's jump at a switch (lean and steer torque), N m.
constexpr double kJumpBound = 1e-3;

struct RouteRun {
  ResultTable table;
  std::vector<double> switch_times;  // where route.mode changes, located by the solver
  std::vector<int> modes_after;
};

std::unique_ptr<CompiledDiagram> compile_route(double speed, double transfer_time) {
  LoadOptions options;
  options.overrides["speed"] = std::to_string(speed);
  options.overrides["transfer_time"] = std::to_string(transfer_time);
  return compile_file(source_path("diagrams/bicycle_route.yaml"), options);
}

RouteRun run_route(const CompiledDiagram& compiled) {
  RouteRun run;
  Simulator simulator(compiled, compiled.diagram().simulation);
  simulator.run(run.table);
  const auto mode = run.table.series("route.mode[0]");
  const auto& times = run.table.times();
  for (int r = 1; r < run.table.rows(); ++r) {
    if (mode[r] == mode[r - 1]) continue;
    for (double event : simulator.event_times())
      if (event > times[r - 1] && event <= times[r]) run.switch_times.push_back(event);
    run.modes_after.push_back(static_cast<int>(mode[r]));
  }
  return run;
}

// The commanded torques [lean, steer] at time t (the end of a run stopped there).
Eigen::Vector2d command_at(const CompiledDiagram& compiled, double t) {
  SimulationSpec spec = compiled.diagram().simulation;
  spec.t_end = t;
  Simulator simulator(compiled, spec);
  ResultTable table;
  simulator.run(table);
  const int last = table.rows() - 1;
  return {table.value(last, table.column("transfer.out[0]")), table.value(last, table.column("transfer.out[1]"))};
}

double jump_at(const CompiledDiagram& compiled, double t_switch) {
  const double window = 1e-7;
  return (command_at(compiled, t_switch + window) - command_at(compiled, t_switch - window)).cwiseAbs().maxCoeff();
}

class BicycleRoute : public ::testing::TestWithParam<double> {};

TEST_P(BicycleRoute, StaysUpThroughTheRouteAndSwitchesWithoutAJump) {
  const double speed = GetParam();
  auto compiled = compile_route(speed, 0.3);
  const RouteRun run = run_route(*compiled);
  ASSERT_EQ(run.switch_times.size(), 2u) << "the route has two switches";
  EXPECT_EQ(run.modes_after, (std::vector<int>{1, 2}));
  EXPECT_NEAR(run.table.times().back(), compiled->diagram().simulation.t_end, 1e-9) << "the run went to the end";

  const auto lean = run.table.series("bike.lean[0]"), steer = run.table.series("bike.steer[0]");
  const auto yaw = run.table.series("bike.yaw[0]"), x = run.table.series("bike.rear_contact[0]");
  const auto& times = run.table.times();
  const BicycleParameters parameters;
  BicycleWhipple bike(parameters, BicycleWhipple::state_for(parameters, 0, 0, 0, 0, speed));
  const control::SteadyTurn turn = control::optimal_posture_turn(bike, 5.0, speed);
  double largest_lean = 0, turn_error = 1e9;
  for (int r = 0; r < run.table.rows(); ++r) {
    largest_lean = std::max(largest_lean, std::abs(lean[r]));
    // The turn's posture is reached while the turn lasts: the smallest error over the turn.
    if (times[r] > run.switch_times[0] && times[r] < run.switch_times[1])
      turn_error = std::min(turn_error, std::max(std::abs(lean[r] - turn.posture.lean),
                                                 std::abs(steer[r] - turn.posture.steer)));
  }
  // Stays up: the lean never exceeds the turn's posture by more than 15 degrees.
  EXPECT_LT(largest_lean, turn.posture.lean + 15 * kDegree);
  EXPECT_LT(turn_error, 0.1 * kDegree) << "the turn LQ reaches the optimal posture";
  // The switches happen where the route says: 10 m along the straight, after half a circle.
  const auto at = [&](const std::vector<double>& series, double t) {
    for (int r = 1; r < run.table.rows(); ++r)
      if (times[r] >= t) return series[r - 1] + (series[r] - series[r - 1]) * (t - times[r - 1]) / (times[r] - times[r - 1]);
    return series.back();
  };
  EXPECT_NEAR(at(x, run.switch_times[0]), 10.0, 0.01);
  EXPECT_NEAR(at(yaw, run.switch_times[1]), M_PI, 0.01);
  // Back to straight running: upright and heading steady at the end.
  EXPECT_LT(std::abs(lean.back()), 1 * kDegree);
  EXPECT_LT(std::abs(steer.back()), 1 * kDegree);

  for (double t_switch : run.switch_times) {
    const double jump = jump_at(*compiled, t_switch);
    std::printf("%g m/s: switch at t = %.6f s, commanded torque jump %.3g N m\n", speed, t_switch, jump);
    EXPECT_LT(jump, kJumpBound) << "t = " << t_switch;
  }
}

TEST_P(BicycleRoute, WithoutTheTransferTheCommandJumps) {
  auto compiled = compile_route(GetParam(), 0.0);
  const RouteRun run = run_route(*compiled);
  ASSERT_GE(run.switch_times.size(), 1u);
  // Entering the turn, the turn LQ's command differs from the straight LQ's by tens of N m.
  const double jump = jump_at(*compiled, run.switch_times[0]);
  std::printf("%g m/s, plain switch: commanded torque jump %.4g N m\n", GetParam(), jump);
  EXPECT_GT(jump, 1000 * kJumpBound);
}

INSTANTIATE_TEST_SUITE_P(Speeds, BicycleRoute, ::testing::Values(3.0, 6.0));

}  // namespace
}  // namespace rigflow::testing
