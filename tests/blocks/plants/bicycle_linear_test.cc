// The benchmark bicycle's linearised equations: coefficient matrices computed from the parameters
// against the values published by Meijaard et al. (2007, eq. 5.4), eigenvalues, and the
// self-stable speed range found by root-finding.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <unsupported/Eigen/MatrixFunctions>
#include <unsupported/Eigen/Polynomials>

#include "blocks/plants/bicycle_linear.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

void expect_relative(const Eigen::Matrix2d& actual, const Eigen::Matrix2d& published, double tolerance) {
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const double scale = std::max(std::abs(published(i, j)), 1e-300);
      if (published(i, j) == 0.0)
        EXPECT_NEAR(actual(i, j), 0.0, 1e-12) << "entry " << i << "," << j;
      else
        EXPECT_LT(std::abs(actual(i, j) - published(i, j)) / scale, tolerance)
            << "entry " << i << "," << j << ": " << actual(i, j) << " vs " << published(i, j);
    }
}

Eigen::VectorXcd eigenvalues_at(double speed) {
  Eigen::Matrix4d a;
  Eigen::Matrix<double, 4, 2> b;
  benchmark_state_space(BicycleParameters{}, speed, &a, &b);
  return Eigen::EigenSolver<Eigen::Matrix4d>(a).eigenvalues();
}

// The largest real part of the eigenvalues of the weave pair or of the capsize mode.
double max_real_part(double speed) {
  const Eigen::VectorXcd lambda = eigenvalues_at(speed);
  double result = -1e300;
  for (int i = 0; i < lambda.size(); ++i) result = std::max(result, lambda[i].real());
  return result;
}

double bisect(double low, double high, double (*f)(double)) {
  double f_low = f(low);
  for (int i = 0; i < 200 && high - low > 1e-13; ++i) {
    const double middle = 0.5 * (low + high), f_middle = f(middle);
    if ((f_middle > 0) == (f_low > 0)) {
      low = middle;
      f_low = f_middle;
    } else {
      high = middle;
    }
  }
  return 0.5 * (low + high);
}

// Real part of the weave pair (the complex eigenvalues) and of the capsize mode (the real
// eigenvalue nearest zero) near the ends of the stable range.
double weave_real_part(double speed) {
  const Eigen::VectorXcd lambda = eigenvalues_at(speed);
  for (int i = 0; i < lambda.size(); ++i)
    if (std::abs(lambda[i].imag()) > 1e-9) return lambda[i].real();
  return 1e300;
}
double capsize_eigenvalue(double speed) {
  const Eigen::VectorXcd lambda = eigenvalues_at(speed);
  double best = 1e300;
  for (int i = 0; i < lambda.size(); ++i)
    if (std::abs(lambda[i].imag()) < 1e-9 && std::abs(lambda[i].real()) < std::abs(best)) best = lambda[i].real();
  return best;
}

TEST(BicycleLinear, MatricesFromParametersMatchPublishedBenchmark) {
  const BenchmarkMatrices m = benchmark_matrices(BicycleParameters{});
  Eigen::Matrix2d mass, damping, gravity_stiffness, speed_stiffness;
  // Meijaard et al. 2007, eq. (5.4), as listed in /work/shared/notes/papers.md.
  mass << 80.81722, 2.31941332208709, 2.31941332208709, 0.29784188199686;
  damping << 0, 33.86641391492494, -0.85035641456978, 1.68540397397560;
  gravity_stiffness << -80.95, -2.59951685249872, -2.59951685249872, -0.80329488458618;
  speed_stiffness << 0, 76.59734589573222, 0, 2.65431523794604;
  expect_relative(m.mass, mass, 1e-10);
  expect_relative(m.damping, damping, 1e-10);
  expect_relative(m.gravity_stiffness, gravity_stiffness, 1e-10);
  expect_relative(m.speed_stiffness, speed_stiffness, 1e-10);
}

TEST(BicycleLinear, EigenvaluesAtThreeMetresPerSecondMatchPublished) {
  // Benchmark eigenvalues at 3 m/s, quoted by paper 002 for its straight-running model.
  const Eigen::VectorXcd lambda = eigenvalues_at(3.0);
  const std::complex<double> expected[] = {{1.7067, 2.3158}, {1.7067, -2.3158}, {-2.6337, 0}, {-10.3510, 0}};
  for (const auto& e : expected) {
    double nearest = 1e300;
    for (int i = 0; i < 4; ++i) nearest = std::min(nearest, std::abs(lambda[i] - e));
    EXPECT_LT(nearest, 1e-4) << "no eigenvalue near " << e;
  }
}

TEST(BicycleLinear, EigenvaluesAreRootsOfTheCharacteristicPolynomial) {
  // An independent route: det(M s^2 + v C1 s + g K0 + v^2 K2) = 0, expanded by hand.
  const BicycleParameters p;
  const BenchmarkMatrices m = benchmark_matrices(p);
  for (double v : {0.5, 2.0, 4.0, 5.0, 7.5, 10.0}) {
    const Eigen::Matrix2d c = v * m.damping, k = p.gravity * m.gravity_stiffness + v * v * m.speed_stiffness;
    // det([m11 s^2 + c11 s + k11, ...]) as a quartic in s, coefficients lowest power first.
    auto entry = [&](int i, int j) { return Eigen::Vector3d(k(i, j), c(i, j), m.mass(i, j)); };
    auto multiply = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
      Eigen::VectorXd r = Eigen::VectorXd::Zero(5);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r[i + j] += x[i] * y[j];
      return r;
    };
    const Eigen::VectorXd polynomial = multiply(entry(0, 0), entry(1, 1)) - multiply(entry(0, 1), entry(1, 0));
    Eigen::PolynomialSolver<double, 4> solver(polynomial);
    const Eigen::VectorXcd roots = solver.roots();
    const Eigen::VectorXcd lambda = eigenvalues_at(v);
    for (int i = 0; i < 4; ++i) {
      double nearest = 1e300;
      for (int j = 0; j < 4; ++j) nearest = std::min(nearest, std::abs(lambda[i] - roots[j]));
      EXPECT_LT(nearest, 1e-8 * std::max(1.0, std::abs(lambda[i]))) << "speed " << v;
    }
  }
}

TEST(BicycleLinear, WeaveAndCapsizeSpeedsMatchPublished) {
  // Meijaard et al. 2007: weave speed 4.292 m/s, capsize speed 6.024 m/s.
  const double weave_speed = bisect(3.0, 5.0, weave_real_part);
  const double capsize_speed = bisect(5.0, 8.0, capsize_eigenvalue);
  EXPECT_NEAR(weave_speed, 4.2924, 1e-4);
  EXPECT_NEAR(capsize_speed, 6.0243, 1e-4);
  // Between them every eigenvalue has a negative real part; outside, one does not.
  EXPECT_LT(max_real_part(5.0), 0.0);
  EXPECT_GT(max_real_part(4.0), 0.0);
  EXPECT_GT(max_real_part(6.5), 0.0);
}

TEST(BicycleLinear, SimulatedResponseMatchesMatrixExponential) {
  auto compiled = compile_text(R"(
rigflow: 1
name: bicycle_linear_response
blocks:
  zero: {type: constant, value: 0}
  bike: {type: bicycle_linear, speed: 3, lean: 0.05, steer_rate: 0.1}
wires:
  - zero.out -> bike.lean_torque
  - zero.out -> bike.steer_torque
log: [bike.state]
simulation:
  t_end: 2
  dt_out: 0.1
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  ResultTable table = simulate(*compiled);
  Eigen::Matrix4d a;
  Eigen::Matrix<double, 4, 2> b;
  benchmark_state_space(BicycleParameters{}, 3.0, &a, &b);
  const Eigen::Vector4d x0(0.05, 0, 0, 0.1);
  ASSERT_GT(table.rows(), 10);
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const Eigen::Vector4d exact = (a * t).exp() * x0;
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(table.value(r, table.column("bike.state[" + std::to_string(i) + "]")), exact[i],
                  1e-6 * std::max(1.0, exact.norm()))
          << "t = " << t << " element " << i;
  }
}

TEST(BicycleLinear, RejectsMeaninglessParameters) {
  EXPECT_NE(load_error("rigflow: 1\nname: x\nblocks:\n  b: {type: bicycle_linear, wheelbase: -1}\n"), "");
  EXPECT_NE(load_error("rigflow: 1\nname: x\nblocks:\n  b: {type: bicycle_linear, rear_body_mass: 0}\n"), "");
}

}  // namespace
}  // namespace rigflow::testing
