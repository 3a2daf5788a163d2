// diagrams/tlip_discrete_lqr.yaml: paper 000's pendulum under a 1 kHz dlqr (ZOH, DARE).
//
// Reference: tests/diagrams/reference/tlip_discrete_lqr_reference.py, which models equation (1)
// with Table 1 itself (numpy), linearises it at the trim of equation (4) (theta2 = -20 deg,
// theta1 = 0.135607 rad, V0 = 0.4015 V), and designs the continuous K (solve_continuous_are;
// the script checks it against the paper's printed K = [-556.3, -95.7, -217.3, -44.3] to 0.3 %)
// and the 1 ms ZOH discrete Kd (cont2discrete + solve_discrete_are), Q = diag(10, 0.1, 10, 0.1),
// R = 1. Paper facts restated in docs/pendulum.md and docs/examples.md.
#include <cmath>
#include <cstdio>

#include "blocks/plants/tlip.h"
#include "tests/support/test_support.h"
#include "tests/support/tlip_reference.h"

namespace rigflow::testing {
namespace tlip_discrete_lqr {

// Rows of tlip_discrete_lqr.csv, in the order the script writes them.
enum Row { kPeriod, kA, kB, kK, kAd, kBd, kKd, kDistance, kMagnitudes };

Eigen::MatrixXd reference(Row row) {
  const auto rows = read_reference_csv("tests/diagrams/reference/tlip_discrete_lqr.csv");
  if (static_cast<size_t>(row) >= rows.size()) {
    ADD_FAILURE() << "tlip_discrete_lqr.csv has no row " << row;
    return {};
  }
  return reference_matrix(rows[row]);
}

double relative(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) { return (got - want).norm() / want.norm(); }

TEST(TlipDiscreteLqr, GainsAgreeWithScipyAndTheirDistanceFromTheContinuousK) {
  auto discrete = compile_file(source_path("diagrams/tlip_discrete_lqr.yaml"));
  auto continuous = compile_file(source_path("diagrams/tlip_momentum.yaml"));
  const StateFeedbackDesign& d = state_feedback(discrete->diagram(), "controller");
  const StateFeedbackDesign& c = state_feedback(continuous->diagram(), "controller");
  ASSERT_TRUE(d.is_discrete());
  EXPECT_DOUBLE_EQ(d.sample_period, reference(kPeriod)(0, 0));
  // rigflow linearises by finite differences; the script by complex steps (exact to rounding).
  EXPECT_LT(relative(c.K, reference(kK)), 1e-5) << c.K;
  EXPECT_LT(relative(d.A, reference(kAd)), 1e-6) << d.A;
  EXPECT_LT(relative(d.B, reference(kBd)), 1e-6) << d.B;
  EXPECT_LT(relative(d.K, reference(kKd)), 1e-5) << d.K;
  // The figure of docs/examples.md: |Kd - K| / |K| = 0.390 %.
  const double distance = relative(d.K, c.K);
  std::printf("Kd = [%.2f, %.3f, %.2f, %.3f], K = [%.2f, %.3f, %.2f, %.3f], |Kd - K| / |K| = %.4f %%\n", d.K(0, 0),
              d.K(0, 1), d.K(0, 2), d.K(0, 3), c.K(0, 0), c.K(0, 1), c.K(0, 2), c.K(0, 3), 100 * distance);
  EXPECT_NEAR(distance, reference(kDistance)(0, 0), 1e-5);
  const Eigen::VectorXcd eigenvalues = (d.A - d.B * d.K).eigenvalues();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) EXPECT_LT(std::abs(eigenvalues[i]), 1.0);
  EXPECT_NEAR(eigenvalues.cwiseAbs().maxCoeff(), reference(kMagnitudes).maxCoeff(), 1e-6);
}

// "Balances" means: the lower link never leaves 0.1 rad of its equilibrium angle (it does not
// topple), and from t = 5 s to the end (6 s) every state is within 1e-3 (rad, rad/s) of the
// equilibrium of equation (4).
TEST(TlipDiscreteLqr, BalancesFromEveryTableTwoState) {
  const std::array<double, 4> equilibrium = tlip_equilibrium();
  for (const TableTwoRow& row : kTableTwo) {
    LoadOptions options;
    char initial[128];
    std::snprintf(initial, sizeof initial, "[%.4f, %.4f, %.4f, %.4f]", row.x[0], row.x[1], row.x[2], row.x[3]);
    options.overrides["plant.initial"] = initial;
    ResultTable table = simulate(*compile_file(source_path("diagrams/tlip_discrete_lqr.yaml"), options));
    ASSERT_GE(table.times().back(), 6.0 - 1e-9);
    EXPECT_NEAR(table.series("plant.x[0]")[0], row.x[0], 1e-12) << "the override took effect";
    double settled = 0, lean = 0, departure = 0;
    for (int r = 0; r < table.rows(); ++r) {
      for (int j = 0; j < 4; ++j) {
        const double deviation =
            std::abs(table.value(r, table.column("plant.x[" + std::to_string(j) + "]")) - equilibrium[j]);
        if (table.times()[r] >= 5.0) settled = std::max(settled, deviation);
        departure = std::max(departure, deviation);
        if (j == 0) lean = std::max(lean, deviation);
      }
    }
    EXPECT_LT(lean, 0.1) << "from " << initial;
    EXPECT_LT(settled, 1e-3) << "from " << initial;
    EXPECT_GT(departure, 1e-3) << "the run started away from the equilibrium";
  }
}

}  // namespace tlip_discrete_lqr
}  // namespace rigflow::testing
