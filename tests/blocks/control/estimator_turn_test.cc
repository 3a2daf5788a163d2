// The estimators' plant route at a bicycle's steady turn (blocks/control/estimator_plant.h):
// `fix: {turn_radius: 5 m, forward_speed: 6 m/s}` on a bicycle_whipple designs on the lean-steer
// model at the optimal-posture turn. References: the posture of paper 002's Fig. 2 procedure
// (lean 0.5839217482 rad, steer 0.1772256135 rad; bicycle_turn_lq.yaml says how it was printed),
// and the regulator's own design of that turn (bicycle_turn_lqr, design: turn), whose model the
// filter must share, so that the two run on one linearisation and one operating point.
#include <cmath>

#include "framework/control/c2d.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace estimator_turn {

constexpr double kLeanTurn = 0.5839217482, kSteerTurn = 0.1772256135;  // rad

// The filter reads the posture's exact measurement [steer, lean rate 0] and the regulator's
// command for the posture (its holding torques), as in a bicycle that rides the turn exactly.
const char* kDiagram = R"(rigflow: 1
name: estimator_turn
blocks:
  bike: {type: bicycle_whipple, speed: 6}
  zero: {type: constant, value: 0}
  posture: {type: constant, value: [0.5839217482, 0.1772256135, 0, 0]}
  reading: {type: constant, value: [0.1772256135, 0]}
  lq: {type: bicycle_turn_lqr, plant: bike, speed: 6, radius: 5, design: turn, Q: [100, 100, 1, 1], R: [0.001, 1]}
  filter: {type: kalman_filter, period: 1 ms, plant: bike, fix: {turn_radius: 5 m, forward_speed: 6 m/s},
           C: [[0, 1, 0, 0], [0, 0, 1, 0]], bias_on: [1], Qn: [1e-14, 1e-14, 1e-12, 1e-8, 1e-9], Rn: [1e-8, 4e-5]}
wires: [zero.out -> bike.lean_torque, zero.out -> bike.steer_torque, zero.out -> bike.drive_torque,
        posture.out -> lq.x, lq.u -> filter.u, reading.out -> filter.y]
log: [filter.x_hat]
simulation: {t_end: 1 s, dt_out: 0.1 s}
)";

TEST(EstimatorTurn, TheFilterSharesTheRegulatorsTurnModel) {
  const auto compiled = compile_text(kDiagram);
  const Diagram& diagram = compiled->diagram();
  const auto* filter = dynamic_cast<const EstimatorDesign*>(diagram.design(diagram.block_index("filter")));
  ASSERT_NE(filter, nullptr);
  const StateFeedbackDesign& lq = state_feedback(diagram, "lq");
  EXPECT_NEAR(lq.x0[0], kLeanTurn, 1e-8);
  EXPECT_NEAR(lq.x0[1], kSteerTurn, 1e-8);
  // The filter's model: the regulator's (A, B) by zero-order hold at 1 ms, with the bias state
  // appended (b' = 0, read by the gyro row).
  const control::StateSpaceModel zoh = control::c2d({lq.A, lq.B, {}, {}}, 1e-3);
  ASSERT_EQ(filter->A.rows(), 5);
  EXPECT_LT((filter->A.topLeftCorner(4, 4) - zoh.A).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((filter->B.topRows(4) - zoh.B).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(filter->A(4, 4), 1.0);
  EXPECT_EQ(filter->C(1, 4), 1.0);
  EXPECT_EQ(filter->C(0, 4), 0.0);
}

// Fed the posture's own measurement and holding torques, the estimate stays at the posture: the
// operating point the filter linearised at is the posture (x_op) held by those torques (u_op). A
// filter linearised elsewhere, or one that took the torques for deviations, would move away.
TEST(EstimatorTurn, TheEstimateOfAnExactTurnStaysAtThePosture) {
  const ResultTable table = simulate_text(kDiagram);
  ASSERT_GE(table.times().back(), 1.0 - 1e-12);
  const double expected[5] = {kLeanTurn, kSteerTurn, 0, 0, 0};
  for (int r = 0; r < table.rows(); ++r)
    for (int j = 0; j < 5; ++j)
      EXPECT_NEAR(table.value(r, table.column("filter.x_hat[" + std::to_string(j) + "]")), expected[j], 1e-7)
          << "state " << j << " at t = " << table.times()[r];
}

}  // namespace estimator_turn
}  // namespace rigflow::testing
