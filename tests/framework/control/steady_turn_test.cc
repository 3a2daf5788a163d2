// Steady turns of the nonlinear bicycle (paper 002, Fig. 2): the optimal posture found by
// control::optimal_posture_turn is checked by simulating the nonlinear model from it (it must
// stay on a circle of the requested radius), against the benchmark's kinematics, against the
// general-purpose linearisation, and against the paper's equation (34) where they agree.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

#include "blocks/plants/bicycle_whipple.h"
#include "framework/control/linearize.h"
#include "framework/control/steady_turn.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

const BicycleParameters kBenchmark;

BicycleWhipple make_bike() { return BicycleWhipple(kBenchmark, BicycleWhipple::state_for(kBenchmark, 0, 0, 0, 0, 5)); }

std::string number(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

class SteadyTurnAtSpeed : public ::testing::TestWithParam<double> {};

TEST_P(SteadyTurnAtSpeed, SimulatedFromTheOptimalPostureTheBicycleStaysOnTheCircle) {
  const double speed = GetParam(), radius = 5.0;
  BicycleWhipple bike = make_bike();
  const control::SteadyTurn turn = control::optimal_posture_turn(bike, radius, speed);
  EXPECT_LT(std::abs(turn.posture.lean_torque), 1e-5);
  // The nonlinear model, held by the constant steer torque alone (the lean torque is zero).
  ResultTable table = simulate_text(
      "rigflow: 1\nname: turn\nblocks:\n  zero: {type: constant, value: 0}\n"
      "  steer_torque: {type: constant, value: " + number(turn.posture.steer_torque) + "}\n"
      "  bike: {type: bicycle_whipple, speed: " + number(speed) + ", lean: " + number(turn.posture.lean) +
      ", steer: " + number(turn.posture.steer) + "}\n"
      "wires:\n  - zero.out -> bike.lean_torque\n  - steer_torque.out -> bike.steer_torque\n"
      "  - zero.out -> bike.drive_torque\nlog: [bike.lean, bike.steer, bike.rear_contact]\n"
      "simulation:\n  t_end: 2\n  dt_out: 0.05\n  solver: {method: adams, rtol: 1e-12, atol: 1e-14}\n");
  ASSERT_GT(table.rows(), 30);
  double angle_error = 0, radius_error = 0;
  for (int r = 0; r < table.rows(); ++r) {
    angle_error = std::max(angle_error, std::abs(table.value(r, table.column("bike.lean[0]")) - turn.posture.lean));
    angle_error = std::max(angle_error, std::abs(table.value(r, table.column("bike.steer[0]")) - turn.posture.steer));
    // Starting at the origin heading along x and turning right, the centre is at (0, R).
    const double x = table.value(r, table.column("bike.rear_contact[0]"));
    const double y = table.value(r, table.column("bike.rear_contact[1]"));
    radius_error = std::max(radius_error, std::abs(std::hypot(x, y - radius) - radius));
  }
  EXPECT_LT(angle_error, 1e-6);
  EXPECT_LT(radius_error, 1e-6);
  // The rear contact travelled a good part of the circle.
  EXPECT_GT(std::hypot(table.value(table.rows() - 1, table.column("bike.rear_contact[0]")),
                       table.value(table.rows() - 1, table.column("bike.rear_contact[1]"))),
            3.0);
}

TEST_P(SteadyTurnAtSpeed, LeanTorqueChangesSignAtTheOptimalPosture) {
  const double speed = GetParam();
  BicycleWhipple bike = make_bike();
  const control::SteadyTurn turn = control::optimal_posture_turn(bike, 5.0, speed);
  const double below = control::hold_posture(bike, 5.0, turn.posture.lean - 1e-7, speed).lean_torque;
  const double above = control::hold_posture(bike, 5.0, turn.posture.lean + 1e-7, speed).lean_torque;
  EXPECT_LT(below * above, 0.0);
  // Roughly the point-mass balance tan(lean) = v^2 / (g R), within 10 percent.
  EXPECT_NEAR(turn.posture.lean, std::atan(speed * speed / (9.81 * 5.0)), 0.1 * turn.posture.lean);
}

TEST_P(SteadyTurnAtSpeed, LinearisationAgreesWithGeneralLinearizer) {
  const double speed = GetParam();
  BicycleWhipple bike = make_bike();
  const control::SteadyTurn turn = control::optimal_posture_turn(bike, 5.0, speed);
  const control::LinearModel model = control::linearize_block(bike, turn.state, turn.inputs);
  const std::array<int, 4> states = bike.posture_states();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(turn.a(i, j), model.A(states[i], states[j]), 1e-6 * std::max(1.0, std::abs(turn.a(i, j))))
          << i << "," << j;
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(turn.b(i, j), model.B(states[i], j), 1e-7) << i << "," << j;
  }
}

INSTANTIATE_TEST_SUITE_P(Speeds, SteadyTurnAtSpeed, ::testing::Values(3.0, 6.0));

TEST(SteadyTurn, SteerForALargeRadiusFollowsTheBenchmarkKinematics) {
  // Upright, the benchmark's kinematics give yaw rate = v steer cos(lambda) / w.
  BicycleWhipple bike = make_bike();
  const double radius = 200.0;
  const double expected = kBenchmark.wheelbase / (radius * std::cos(kBenchmark.steer_axis_tilt));
  EXPECT_NEAR(control::steer_for_radius(bike, radius, 0.0), expected, 1e-4 * expected);
  EXPECT_NEAR(control::steer_for_radius(bike, -radius, 0.0), -expected, 1e-4 * expected);
}

TEST(SteadyTurn, Figures4And5SteerVariesLittleAndLeanTorqueAlmostLinearly) {
  BicycleWhipple bike = make_bike();
  std::vector<double> leans;
  for (int degrees = 0; degrees <= 40; degrees += 2) leans.push_back(degrees * M_PI / 180);
  const auto postures = control::sweep_postures(bike, 5.0, 6.0, leans);
  double lowest = 1e9, highest = -1e9;
  for (const auto& p : postures) {
    lowest = std::min(lowest, p.steer);
    highest = std::max(highest, p.steer);
  }
  EXPECT_LT((highest - lowest) * 180 / M_PI, 4.0);  // Fig. 4: less than 4 degrees over 40
  const double first = postures.front().lean_torque, last = postures.back().lean_torque;
  EXPECT_GT(first, 0.0);
  EXPECT_LT(last, 0.0);
  for (size_t k = 0; k < postures.size(); ++k) {  // Fig. 5: close to the chord
    const double chord = first + (last - first) * static_cast<double>(k) / (postures.size() - 1);
    EXPECT_NEAR(postures[k].lean_torque, chord, 0.05 * (first - last)) << "lean " << leans[k];
  }
}

TEST(SteadyTurn, ComparedWithPaperEquation34) {
  // Paper 002, eq. (34): R = 5 m at a rear wheel speed of 20 rad/s (6 m/s).
  BicycleWhipple bike = make_bike();
  const control::SteadyTurn turn = control::optimal_posture_turn(bike, 5.0, 6.0);
  Eigen::Matrix4d paper_a;
  paper_a << 0, 0, 1, 0, 0, 0, 0, 1, 8.5, -15.8, -0.73, -2.3, -22.2, -177, 24.7, -16.6;
  Eigen::Matrix<double, 4, 2> paper_b;
  paper_b << 0, 0, 0, 0, 0.014, -0.079, -0.079, 5.6;
  // Where the velocity- and input-dependent terms are concerned the models agree within 6 %.
  for (int i = 2; i < 4; ++i) {
    for (int j = 2; j < 4; ++j) EXPECT_NEAR(turn.a(i, j), paper_a(i, j), 0.06 * std::abs(paper_a(i, j))) << i << j;
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(turn.b(i, j), paper_b(i, j), 0.06 * std::abs(paper_b(i, j))) << i << j;
  }
  // The position columns differ (docs/bicycle.md); the pole pattern is the same: a stable
  // complex pair, one stable and one unstable real pole.
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::Matrix4d>(turn.a).eigenvalues();
  int complex_stable = 0, real_stable = 0, real_unstable = 0;
  for (int i = 0; i < 4; ++i) {
    if (std::abs(poles[i].imag()) > 1e-9 && poles[i].real() < 0) ++complex_stable;
    if (std::abs(poles[i].imag()) <= 1e-9) ++(poles[i].real() < 0 ? real_stable : real_unstable);
  }
  EXPECT_EQ(complex_stable, 2);
  EXPECT_EQ(real_stable, 1);
  EXPECT_EQ(real_unstable, 1);
}

TEST(SteadyTurn, RejectsABlockWithoutSteadyTurns) {
  auto compiled = compile_text("rigflow: 1\nname: x\nblocks:\n  c: {type: constant, value: 1}\n");
  EXPECT_THROW(control::optimal_posture_turn(compiled->diagram().block(0), 5.0, 6.0), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
