// Paper 002, Figs. 7-8 with the nonlinear bicycle: started 5 degrees off the R = 5 m optimal
// posture in lean and steer, the LQ designed at the turn returns to it within 0.1 degree in
// 3 s; the LQ designed at straight running does not (it keeps a large offset from the turn).
// The reference posture is recomputed here by control::optimal_posture_turn, not read from
// the diagrams.
#include <cmath>

#include <Eigen/Eigenvalues>

#include "blocks/plants/bicycle_turn_lqr.h"
#include "blocks/plants/bicycle_whipple.h"
#include "framework/control/care.h"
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

const StateFeedbackDesign& controller(const CompiledDiagram& compiled) { return state_feedback(compiled.diagram(), "lq"); }

TEST(BicycleTurnLqr, StraightDesignEqualsTheDesignOnTheBenchmarkModel) {
  // The benchmark's closed-form linear model is an independent route to the same gain.
  auto compiled = compile_file(source_path("diagrams/bicycle_straight_lq.yaml"));
  Eigen::Matrix4d a;
  Eigen::Matrix<double, 4, 2> b;
  benchmark_state_space(BicycleParameters{}, 6.0, &a, &b);
  const Eigen::Vector4d q(100, 100, 1, 1);
  const Eigen::MatrixXd expected = control::lqr_gain(a, b, q.asDiagonal().toDenseMatrix(),
                                                     Eigen::Vector2d(0.001, 1).asDiagonal().toDenseMatrix());
  const auto& gain = controller(*compiled).K;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(gain(i, j), expected(i, j), 1e-5 * expected.cwiseAbs().maxCoeff());
  EXPECT_EQ(controller(*compiled).x0.norm(), 0.0);
}

TEST(BicycleTurnLqr, TurnDesignIsAtTheOptimalPostureAndStabilisesIt) {
  auto compiled = compile_file(source_path("diagrams/bicycle_turn_lq.yaml"));
  const BicycleParameters parameters;
  BicycleWhipple bike(parameters, BicycleWhipple::state_for(parameters, 0, 0, 0, 0, 6.0));
  const control::SteadyTurn turn = control::optimal_posture_turn(bike, 5.0, 6.0);
  const StateFeedbackDesign& lq = controller(*compiled);
  EXPECT_NEAR(lq.x0[0], turn.posture.lean, 1e-12);
  EXPECT_NEAR(lq.x0[1], turn.posture.steer, 1e-12);
  EXPECT_NEAR(lq.u0[1], turn.posture.steer_torque, 1e-9);
  const Eigen::Matrix4d closed = turn.a - turn.b * lq.K;
  EXPECT_LT(Eigen::EigenSolver<Eigen::Matrix4d>(closed).eigenvalues().real().maxCoeff(), 0.0);
}

TEST(BicycleTurnLqr, RejectsAPlantWithoutSteadyTurns) {
  EXPECT_NE(load_error("rigflow: 1\nname: x\nblocks:\n  c: {type: constant, value: [0, 0, 0, 0]}\n"
                       "  lq: {type: bicycle_turn_lqr, plant: c, speed: 6}\nwires:\n  - c.out -> lq.x\n"),
            "");
}

}  // namespace
}  // namespace rigflow::testing
