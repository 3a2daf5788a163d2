// The nonlinear Whipple bicycle against the benchmark of Meijaard et al. (2007): its
// linearisation about upright straight running (computed here by central differences of the
// block's own derivatives) must give the published M, C1, K0, K2; energy is conserved without
// inputs; and the uncontrolled bicycle is self-stable at 5 m/s and falls at 3 m/s.
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "blocks/plants/bicycle_whipple.h"
#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

using State = BicycleWhipple::State;

struct LeanSteerModel {
  Eigen::Matrix2d stiffness, damping, mass;
};

// Linearises the lean-steer dynamics at upright straight running at `speed`, and recovers
// M = (d acceleration / d torque)^-1, K = -M d acc/dq, C = -M d acc/dq'.
LeanSteerModel linearise_upright(double speed) {
  BicycleWhipple bike(BicycleParameters{}, BicycleWhipple::state_for(BicycleParameters{}, 0, 0, 0, 0, speed));
  BlockEvaluator evaluator(bike);
  const Eigen::VectorXd x0 = bike.initial_state();
  evaluator.set_inputs(Eigen::Vector3d::Zero());
  const int columns[4] = {State::kLean, State::kSteer, State::kLeanRate, State::kSteerRate};
  Eigen::Matrix<double, 2, 4> jacobian;
  for (int j = 0; j < 4; ++j) {
    // Fourth-order central differences, then one Richardson step (error ~h^6).
    auto derivative = [&](double h) {
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      const double offsets[4] = {-2, -1, 1, 2}, weights[4] = {1, -8, 8, -1};
      for (int k = 0; k < 4; ++k) {
        Eigen::VectorXd x = x0;
        x[columns[j]] += offsets[k] * h;
        evaluator.set_state(x);
        const Eigen::VectorXd dx = evaluator.derivatives();
        sum += weights[k] / (12 * h) * Eigen::Vector2d(dx[State::kLeanRate], dx[State::kSteerRate]);
      }
      return sum;
    };
    const Eigen::Vector2d coarse = derivative(2e-4), fine = derivative(1e-4);
    jacobian.col(j) = fine + (fine - coarse) / 15.0;
  }
  evaluator.set_state(x0);
  Eigen::Matrix2d influence;
  const Eigen::VectorXd free = evaluator.derivatives();
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    u[j] = 1.0;
    evaluator.set_inputs(u);
    const Eigen::VectorXd dx = evaluator.derivatives();
    influence.col(j) << dx[State::kLeanRate] - free[State::kLeanRate], dx[State::kSteerRate] - free[State::kSteerRate];
  }
  LeanSteerModel model;
  model.mass = influence.inverse();
  model.stiffness = -model.mass * jacobian.leftCols(2);
  model.damping = -model.mass * jacobian.rightCols(2);
  return model;
}

// Published values (Meijaard et al. 2007, eq. 5.4; /work/shared/notes/papers.md).
struct Published {
  Eigen::Matrix2d mass, damping, gravity_stiffness, speed_stiffness;
  Published() {
    mass << 80.81722, 2.31941332208709, 2.31941332208709, 0.29784188199686;
    damping << 0, 33.86641391492494, -0.85035641456978, 1.68540397397560;
    gravity_stiffness << -80.95, -2.59951685249872, -2.59951685249872, -0.80329488458618;
    speed_stiffness << 0, 76.59734589573222, 0, 2.65431523794604;
  }
};

void expect_close(const Eigen::Matrix2d& actual, const Eigen::Matrix2d& expected, double relative,
                  const char* what) {
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      if (expected(i, j) == 0.0)
        EXPECT_NEAR(actual(i, j), 0.0, 1e-7) << what << " " << i << "," << j;
      else
        EXPECT_LT(std::abs(actual(i, j) / expected(i, j) - 1.0), relative)
            << what << " " << i << "," << j << ": " << actual(i, j) << " vs " << expected(i, j);
    }
}

TEST(BicycleWhipple, LinearisationGivesPublishedBenchmarkMatrices) {
  const Published published;
  const double g = 9.81, v1 = 2.0, v2 = 5.0;
  const LeanSteerModel slow = linearise_upright(v1), fast = linearise_upright(v2);
  // K(v) = g K0 + v^2 K2 at two speeds gives K0 and K2; C(v) = v C1.
  const Eigen::Matrix2d speed_stiffness = (fast.stiffness - slow.stiffness) / (v2 * v2 - v1 * v1);
  const Eigen::Matrix2d gravity_stiffness = (slow.stiffness - v1 * v1 * speed_stiffness) / g;
  expect_close(slow.mass, published.mass, 1e-6, "M at 2 m/s");
  expect_close(fast.mass, published.mass, 1e-6, "M at 5 m/s");
  expect_close(slow.damping / v1, published.damping, 1e-6, "C1 at 2 m/s");
  expect_close(fast.damping / v2, published.damping, 1e-6, "C1 at 5 m/s");
  expect_close(gravity_stiffness, published.gravity_stiffness, 1e-6, "K0");
  expect_close(speed_stiffness, published.speed_stiffness, 1e-6, "K2");
  // A third speed checks the speed dependence is exactly quadratic and linear.
  const LeanSteerModel third = linearise_upright(7.0);
  expect_close(third.stiffness, g * published.gravity_stiffness + 49.0 * published.speed_stiffness, 1e-6, "K at 7");
  expect_close(third.damping / 7.0, published.damping, 1e-6, "C1 at 7 m/s");
}

double max_real_part_of_linearisation(double speed) {
  const LeanSteerModel m = linearise_upright(speed);
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a.block<2, 2>(0, 2).setIdentity();
  a.block<2, 2>(2, 0) = -m.mass.inverse() * m.stiffness;
  a.block<2, 2>(2, 2) = -m.mass.inverse() * m.damping;
  return Eigen::EigenSolver<Eigen::Matrix4d>(a).eigenvalues().real().maxCoeff();
}

TEST(BicycleWhipple, LinearisationGivesWeaveAndCapsizeSpeeds) {
  auto bisect = [](double low, double high) {  // f(low) and f(high) of opposite signs
    const bool low_positive = max_real_part_of_linearisation(low) > 0;
    while (high - low > 1e-6) {
      const double middle = 0.5 * (low + high);
      ((max_real_part_of_linearisation(middle) > 0) == low_positive ? low : high) = middle;
    }
    return 0.5 * (low + high);
  };
  EXPECT_NEAR(bisect(4.0, 5.0), 4.2924, 1e-4);  // weave speed, Meijaard et al. 2007
  EXPECT_NEAR(bisect(5.5, 6.5), 6.0243, 1e-4);  // capsize speed
}

std::string free_bicycle(double speed, const std::string& initial, double t_end, const std::string& rtol) {
  return "rigflow: 1\nname: free_bicycle\nblocks:\n  zero: {type: constant, value: 0}\n"
         "  bike: {type: bicycle_whipple, speed: " + std::to_string(speed) + ", " + initial + "}\n"
         "wires:\n  - zero.out -> bike.lean_torque\n  - zero.out -> bike.steer_torque\n"
         "  - zero.out -> bike.drive_torque\n"
         "log: [bike.lean, bike.steer, bike.energy, bike.forward_speed, bike.pitch]\n"
         "simulation:\n  t_end: " + std::to_string(t_end) + "\n  dt_out: 0.01\n"
         "  solver: {method: adams, rtol: " + rtol + ", atol: 1e-12}\n";
}

TEST(BicycleWhipple, EnergyIsConservedWithoutInputs) {
  // A large weave at 4.6 m/s (inside the stable range, but far from linear) for 10 s.
  ResultTable table = simulate_text(free_bicycle(4.6, "lean_rate: 0.5, steer: 0.05", 10.0, "1e-11"));
  const auto energy = table.series("bike.energy[0]"), lean = table.series("bike.lean[0]");
  ASSERT_GT(table.rows(), 900);
  double largest_lean = 0, largest_drift = 0;
  for (int r = 0; r < table.rows(); ++r) {
    largest_lean = std::max(largest_lean, std::abs(lean[r]));
    largest_drift = std::max(largest_drift, std::abs(energy[r] - energy[0]));
  }
  EXPECT_GT(largest_lean, 0.05);  // the motion is not trivial
  EXPECT_LT(largest_drift / std::abs(energy[0]), 1e-6) << "energy " << energy[0];
}

TEST(BicycleWhipple, SelfStableAtFiveMetresPerSecond) {
  ResultTable table = simulate_text(free_bicycle(5.0, "lean_rate: 0.5", 10.0, "1e-8"));
  const auto lean = table.series("bike.lean[0]"), speed = table.series("bike.forward_speed[0]");
  double early = 0, late = 0;
  for (int r = 0; r < table.rows(); ++r) {
    if (table.times()[r] < 2.0) early = std::max(early, std::abs(lean[r]));
    if (table.times()[r] > 8.0) late = std::max(late, std::abs(lean[r]));
  }
  EXPECT_GT(early, 0.02);
  EXPECT_LT(late, 0.05 * early) << "the weave does not decay";
  EXPECT_NEAR(speed.back(), 5.0, 0.05);  // little energy goes into the decaying lean
}

TEST(BicycleWhipple, FallsAtThreeMetresPerSecond) {
  ResultTable table = simulate_text(free_bicycle(3.0, "lean_rate: 0.05", 3.0, "1e-8"));
  const auto lean = table.series("bike.lean[0]");
  double largest = 0;
  for (double value : lean) largest = std::max(largest, std::abs(value));
  EXPECT_GT(largest, 0.5) << "a growing weave was expected";
}

TEST(BicycleWhipple, FrontContactStaysAWheelbaseAheadWhenUpright) {
  BicycleWhipple bike(BicycleParameters{}, BicycleWhipple::state_for(BicycleParameters{}, 0, 0, 0, 0, 5.0));
  const BicycleGeometry g = bike.dynamics().geometry(0, 0);
  EXPECT_TRUE(g.converged);
  EXPECT_NEAR(g.pitch, 0.0, 1e-14);
  EXPECT_NEAR(g.front_contact.x(), 1.02, 1e-14);
  // Leaned and steered: the front contact is on the ground, at a pitch of a few milliradians.
  const BicycleGeometry leaned = bike.dynamics().geometry(0.3, 0.4);
  EXPECT_TRUE(leaned.converged);
  EXPECT_NEAR(leaned.front_contact.z(), 0.0, 1e-14);
}

TEST(BicycleWhipple, RejectsAnInitialLeanBeyondNinetyDegrees) {
  EXPECT_NE(load_error("rigflow: 1\nname: x\nblocks:\n  b: {type: bicycle_whipple, lean: 100 deg}\n"), "");
}

}  // namespace
}  // namespace rigflow::testing
