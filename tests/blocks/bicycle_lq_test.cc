// Paper 002, Figs. 7-8 with the nonlinear bicycle: started 5 degrees off the R = 5 m optimal
// posture in lean and steer, the LQ designed at the turn returns to it within 0.1 degree in
// 3 s; the LQ designed at straight running does not (it keeps a large offset from the turn).
// The reference posture is recomputed here by control::optimal_posture_turn, not read from
// the diagrams.
#include <cmath>

#include "blocks/plants/bicycle_whipple.h"
#include "framework/control/steady_turn.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

struct Offsets {
  double settled = 0;  // largest |lean|, |steer| error from the turn's posture after 3 s, deg
  double final = 0;    // at the end, deg
};

Offsets run(const std::string& diagram, double speed) {
  const BicycleParameters parameters;
  BicycleWhipple bike(parameters, BicycleWhipple::state_for(parameters, 0, 0, 0, 0, speed));
  const control::SteadyTurn turn = control::optimal_posture_turn(bike, 5.0, speed);
  ResultTable table = simulate(*compile_file(source_path(diagram)));
  const auto lean = table.series("bike.lean[0]"), steer = table.series("bike.steer[0]");
  Offsets offsets;
  for (int r = 0; r < table.rows(); ++r) {
    const double error = std::max(std::abs(lean[r] - turn.posture.lean), std::abs(steer[r] - turn.posture.steer));
    if (table.times()[r] >= 3.0) offsets.settled = std::max(offsets.settled, error * 180 / M_PI);
    offsets.final = error * 180 / M_PI;
  }
  return offsets;
}

TEST(BicycleLq, TurningLqConvergesToTheTurnAtSixMetresPerSecond) {
  EXPECT_LT(run("diagrams/bicycle_turn_lq.yaml", 6.0).settled, 0.1);
}

TEST(BicycleLq, TurningLqConvergesToTheTurnAtThreeMetresPerSecond) {
  EXPECT_LT(run("diagrams/bicycle_turn_lq_3ms.yaml", 3.0).settled, 0.1);
}

TEST(BicycleLq, StraightRunningLqKeepsAnOffsetAtSixMetresPerSecond) {
  EXPECT_GT(run("diagrams/bicycle_straight_lq.yaml", 6.0).final, 5.0);
}

TEST(BicycleLq, StraightRunningLqKeepsAnOffsetAtThreeMetresPerSecond) {
  EXPECT_GT(run("diagrams/bicycle_straight_lq_3ms.yaml", 3.0).final, 5.0);
}

}  // namespace
}  // namespace rigflow::testing
