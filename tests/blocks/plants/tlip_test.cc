// The tlip plant: energy conservation against an energy computed independently from the
// Cartesian positions of the point masses, a hand linearisation against the numerical one,
// and the trimmed operating point against equation (4) (cos form) and papers.md.
#include <Eigen/LU>
#include <cmath>

#include "blocks/plants/tlip.h"
#include "framework/block_evaluator.h"
#include "framework/control/linearize.h"
#include "framework/control/trim.h"
#include "tests/blocks/plants/tlip_energy_reference.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Tlip, ConservesEnergyWithoutDampingBackEmfOrVoltage) {
  ResultTable table = simulate_text(R"(
rigflow: 1
name: tlip_energy
blocks:
  voltage: {type: constant, value: 0}
  plant: {type: tlip, B: 0, Kb: 0, initial: [0.3, 0.5, -0.4, 1.0]}
wires:
  - voltage.out -> plant.V
log: [plant.x, plant.energy]
simulation:
  t_end: 3 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-11, atol: 1e-12}
)");
  const TlipParameters p;
  const auto t1 = table.series("plant.x[0]"), w1 = table.series("plant.x[1]");
  const auto t2 = table.series("plant.x[2]"), w2 = table.series("plant.x[3]");
  const auto block_energy = table.series("plant.energy[0]");
  const double e0 = cartesian_energy(p, t1[0], w1[0], t2[0], w2[0]);
  // The pendulum falls: the motion is large, so conservation is a real check.
  double largest_angle = 0;
  for (int r = 0; r < table.rows(); ++r) {
    const double e = cartesian_energy(p, t1[r], w1[r], t2[r], w2[r]);
    EXPECT_NEAR(e, e0, 1e-7 * std::abs(e0)) << "at t = " << table.times()[r];
    // The block's energy output differs from the Cartesian one only by its zero of potential.
    EXPECT_NEAR(block_energy[r] - block_energy[0], e - e0, 1e-9);
    largest_angle = std::max(largest_angle, std::abs(t1[r]));
  }
  EXPECT_GT(largest_angle, 2.0);
}

TEST(Tlip, BackEmfDissipatesAtTheRateOfEquationOne) {
  // dE/dt = -(Kt Kb / R) theta2'^2 with V = 0: the energy falls monotonically.
  ResultTable table = simulate_text(R"(
rigflow: 1
name: tlip_damped
blocks:
  voltage: {type: constant, value: 0}
  plant: {type: tlip, initial: [0.05, 0, -0.2, 2.0]}
wires:
  - voltage.out -> plant.V
log: [plant.x, plant.energy]
simulation:
  t_end: 0.5 s
  dt_out: 0.0001 s
  solver: {method: bdf, rtol: 1e-11, atol: 1e-12}
)");
  const TlipParameters p;
  const auto energy = table.series("plant.energy[0]"), w2 = table.series("plant.x[3]");
  const double damping = p.Kt * p.Kb / p.R;
  double dissipated = 0;  // trapezoidal integral of the dissipated power
  for (int r = 1; r < table.rows(); ++r) {
    const double dt = table.times()[r] - table.times()[r - 1];
    dissipated += 0.5 * dt * damping * (w2[r] * w2[r] + w2[r - 1] * w2[r - 1]);
    EXPECT_LE(energy[r], energy[r - 1] + 1e-9);
  }
  EXPECT_NEAR(energy.back() - energy.front(), -dissipated, 1e-4 * dissipated);
}

struct Equilibrium {
  double theta1, voltage;
};

// Equation (4) with the erratum fixed (cos in the denominator) and V0 = (R/Kt) M5 sin(theta1 + theta2).
Equilibrium equation_four(const TlipParameters& p, double theta2) {
  const TlipCoefficients c = tlip_coefficients(p);
  const double theta1 = std::atan(-c.M5 * std::sin(theta2) / (c.M4 + c.M5 * std::cos(theta2)));
  return {theta1, p.R / p.Kt * c.M5 * std::sin(theta1 + theta2)};
}

TEST(Tlip, TrimWithThetaTwoFixedMatchesEquationFour) {
  const TlipParameters p;
  Tlip plant(p);
  const double theta2 = -20 * kPi / 180;
  const control::TrimResult trim =
      control::trim_block(plant, {{"theta2", theta2}}, Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(1));
  const Equilibrium expected = equation_four(p, theta2);
  EXPECT_NEAR(trim.x[0], expected.theta1, 1e-9);
  EXPECT_NEAR(trim.u[0], expected.voltage, 1e-9);
  // papers.md: theta1 = 0.135607 rad (7.770 deg), V0 = 0.4015 V
  EXPECT_NEAR(trim.x[0], 0.135607, 5e-7);
  EXPECT_NEAR(trim.u[0], 0.4015, 5e-5);
  EXPECT_NEAR(trim.x[1], 0, 1e-12);
  EXPECT_NEAR(trim.x[3], 0, 1e-12);
  EXPECT_LT(trim.residual, 1e-9);
  // The centre of mass is over the edge at the equilibrium.
  BlockEvaluator evaluator(plant);
  evaluator.set_state(trim.x);
  evaluator.set_input(0, trim.u);
  EXPECT_NEAR(evaluator.output(1)[0], 0, 1e-9);
}

// The linearisation derived by hand: at rest, d(q'')/dq = -M^-1 dG/dq (the M' term multiplies
// tau - C - G = 0), d(q'')/dq' = -M^-1 diag(0, B + Kt Kb/R), d(q'')/dV = M^-1 [0, Kt/R].
void hand_linearisation(const TlipParameters& p, double theta1, double theta2, Eigen::Matrix4d& A,
                        Eigen::Vector4d& B) {
  const TlipCoefficients c = tlip_coefficients(p);
  Eigen::Matrix2d M;
  M << 2 * c.M1 + 2 * c.M2 + 2 * c.M3 * std::cos(theta2), 2 * c.M2 + c.M3 * std::cos(theta2),
      2 * c.M2 + c.M3 * std::cos(theta2), 2 * c.M2 + p.Jm;
  const double c1 = std::cos(theta1), c12 = std::cos(theta1 + theta2);
  Eigen::Matrix2d gravity_jacobian;
  gravity_jacobian << c.M4 * c1 + c.M5 * c12, c.M5 * c12, c.M5 * c12, c.M5 * c12;
  Eigen::Matrix2d damping = Eigen::Matrix2d::Zero();
  damping(1, 1) = p.B + p.Kt * p.Kb / p.R;
  const Eigen::Matrix2d stiffness = -M.inverse() * gravity_jacobian, friction = -M.inverse() * damping;
  const Eigen::Vector2d input = M.inverse() * Eigen::Vector2d(0, p.Kt / p.R);
  A.setZero();
  A(0, 1) = 1;
  A(2, 3) = 1;
  for (int i = 0; i < 2; ++i) {
    A(2 * i + 1, 0) = stiffness(i, 0);
    A(2 * i + 1, 2) = stiffness(i, 1);
    A(2 * i + 1, 1) = friction(i, 0);
    A(2 * i + 1, 3) = friction(i, 1);
  }
  B << 0, input(0), 0, input(1);
}

TEST(Tlip, NumericalLinearisationMatchesHandDerivation) {
  const TlipParameters p;
  Tlip plant(p);
  const double theta2 = -20 * kPi / 180;
  const Equilibrium eq = equation_four(p, theta2);
  Eigen::Vector4d x0(eq.theta1, 0, theta2, 0);
  const control::LinearModel model = control::linearize_block(plant, x0, Eigen::VectorXd::Constant(1, eq.voltage));
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
  hand_linearisation(p, eq.theta1, theta2, A, B);
  EXPECT_LT((model.A - A).cwiseAbs().maxCoeff(), 1e-6 * A.cwiseAbs().maxCoeff()) << model.A << "\n\n" << A;
  EXPECT_LT((model.B - B).cwiseAbs().maxCoeff(), 1e-6 * B.cwiseAbs().maxCoeff()) << model.B;
  // papers.md: the exact linearisation (the paper prints 37.70, -62.71, -9.86, 21.0).
  EXPECT_NEAR(A(1, 0), 37.758, 5e-4);
  EXPECT_NEAR(A(3, 3), -63.694, 5e-4);
  EXPECT_NEAR(B(1), -10.012, 5e-4);
  EXPECT_NEAR(B(3), 21.331, 5e-4);
}

TEST(Tlip, CentreOfMassAngleMatchesPointMasses) {
  const TlipParameters p;
  Tlip plant(p);
  BlockEvaluator evaluator(plant);
  const double theta1 = 0.4, theta2 = -0.9;
  evaluator.set_state(Eigen::Vector4d(theta1, 0.3, theta2, -0.2));
  evaluator.set_input(0, Eigen::VectorXd::Zero(1));
  double horizontal = 0, vertical = 0;
  const double masses[] = {p.m1, p.m2, p.m3, p.m4};
  const double lower[] = {p.l1 / 2, p.l1, p.l1, p.l1}, upper[] = {0, 0, p.l2 / 2, p.l2};
  for (int i = 0; i < 4; ++i) {
    horizontal += masses[i] * (lower[i] * std::sin(theta1) + upper[i] * std::sin(theta1 + theta2));
    vertical += masses[i] * (lower[i] * std::cos(theta1) + upper[i] * std::cos(theta1 + theta2));
  }
  EXPECT_NEAR(evaluator.output(1)[0], std::atan2(horizontal, vertical), 1e-12);
}

TEST(Tlip, DeclaresNoFeedthroughAndRejectsBadParameters) {
  Tlip plant{TlipParameters{}};
  for (int o = 0; o < 3; ++o) EXPECT_FALSE(plant.has_direct_feedthrough(o, 0));
  EXPECT_EQ(plant.state_names()[2], "theta2");
  const std::string error = load_error(R"(
rigflow: 1
name: bad
blocks:
  voltage: {type: constant, value: 0}
  plant: {type: tlip, R: 0}
wires:
  - voltage.out -> plant.V
)");
  EXPECT_NE(error.find("test.yaml:"), std::string::npos) << error;
  EXPECT_NE(error.find("resistance R must be positive"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigflow::testing
