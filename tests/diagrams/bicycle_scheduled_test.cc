// diagrams/bicycle_scheduled.yaml and bicycle_scheduled_single_gain.yaml: paper 002's bicycle
// accelerating from 3 to 7 m/s under straight-running LQ gains designed at 2, ..., 8 m/s and
// interpolated on the forward speed by a lookup_table, and under the one gain designed at 5 m/s.
//
// Reference: tests/diagrams/reference/bicycle_scheduled_reference.py designs the same gains
// (Q = diag(100, 100, 1, 1), R = diag(0.001, 1)) with scipy.linalg.solve_continuous_are on the
// linearised equations M q'' + v C1 q' + (g K0 + v^2 K2) q = f whose matrices Meijaard et al.
// (2007, eq. 5.4) publish (restated in ../shared/notes/papers.md), and checks them by the
// benchmark's self-stable range, 4.29 to 6.02 m/s (the same paper). rigflow designs on its own
// nonlinear Whipple model linearised by finite differences, so the two agree only if both the
// model and the design are right.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace bicycle_scheduled {

const double kSpeeds[] = {2, 3, 4, 5, 6, 7, 8};

// Row 0 of bicycle_scheduled.csv is the speeds, rows 1..7 the gains (2 x 4) at each, row 8 the
// weave and capsize speeds, row 9 the worst |lean| (deg) of the runs on the linear model.
enum { kSpeedsRow = 0, kWorstLeanRow = 9 };
Eigen::MatrixXd reference(size_t row) {
  const auto rows = read_reference_csv("tests/diagrams/reference/bicycle_scheduled.csv");
  if (row >= rows.size()) {
    ADD_FAILURE() << "bicycle_scheduled.csv has no row " << row;
    return {};
  }
  return reference_matrix(rows[row]);
}

double relative(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) { return (got - want).norm() / want.norm(); }

TEST(BicycleScheduled, DesignedGainsAgreeWithScipyOnTheBenchmarkMatrices) {
  auto compiled = compile_file(source_path("diagrams/bicycle_scheduled.yaml"));
  const Diagram& diagram = compiled->diagram();
  const Eigen::MatrixXd speeds = reference(kSpeedsRow);
  ASSERT_EQ(speeds.size(), 7);
  const int table = diagram.block_index("gains");
  const Eigen::VectorXd& rows = diagram.parameter_values(table).at(diagram.block(table).parameter_index("table"));
  ASSERT_EQ(rows.size(), 7 * 8);
  double largest = 0;
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(speeds(0, i), kSpeeds[i]);
    const std::string name = "lq" + std::to_string(static_cast<int>(kSpeeds[i]));
    const StateFeedbackDesign& d = state_feedback(diagram, name);
    const Eigen::MatrixXd want = reference(1 + i);
    EXPECT_LT(relative(d.K, want), 1e-5) << name << "\n" << d.K << "\nwant\n" << want;
    largest = std::max(largest, relative(d.K, want));
    // The table's row i is that K, row-major.
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 4; ++c) EXPECT_EQ(rows[8 * i + 4 * r + c], d.K(r, c)) << name;
  }
  std::printf("largest |K - K_scipy| / |K_scipy| of the seven designs: %.2g\n", largest);
  auto single = compile_file(source_path("diagrams/bicycle_scheduled_single_gain.yaml"));
  EXPECT_LT(relative(state_feedback(single->diagram(), "lq").K, reference(4)), 1e-5);
}

struct LeanRun {
  double worst_lean = 0, final_lean = 0, final_speed = 0, slowest = 1e9, fastest = 0;
};

LeanRun run(const std::string& diagram) {
  const ResultTable table = simulate(*compile_file(source_path(diagram)));
  const auto lean = table.series("bike.lean[0]"), speed = table.series("bike.forward_speed[0]");
  LeanRun r;
  for (size_t i = 0; i < lean.size(); ++i) {
    r.worst_lean = std::max(r.worst_lean, std::abs(lean[i]));
    r.slowest = std::min(r.slowest, speed[i]);
    r.fastest = std::max(r.fastest, speed[i]);
  }
  r.final_lean = lean.back();
  r.final_speed = speed.back();
  return r;
}

// Upright: the lean never exceeds 10 degrees and ends within 0.1 degree of upright (the last push
// ends at 6.7 s, the run at 8 s); the speed loop takes the bicycle from 3 to 7 m/s.
TEST(BicycleScheduled, BothStayUprightThroughTheAccelerationAndTheFiguresAreReported) {
  const double degree = 3.14159265358979323846 / 180;
  const LeanRun scheduled = run("diagrams/bicycle_scheduled.yaml");
  const LeanRun single = run("diagrams/bicycle_scheduled_single_gain.yaml");
  for (const LeanRun* r : {&scheduled, &single}) {
    EXPECT_LT(r->worst_lean, 10 * degree);
    EXPECT_LT(std::abs(r->final_lean), 0.1 * degree);
    EXPECT_NEAR(r->slowest, 3, 0.05);
    EXPECT_NEAR(r->final_speed, 7, 0.05);
  }
  std::printf("worst |lean|: scheduled %.4f deg, single gain (5 m/s) %.4f deg; speed %.3f -> %.3f m/s\n",
              scheduled.worst_lean / degree, single.worst_lean / degree, scheduled.slowest, scheduled.final_speed);
  // The script's run of the same loops on the linear model (constant-speed equations at the
  // current speed) leaves out the terms of the acceleration; the worst leans, which come after
  // pushes during or just before the acceleration, are 4 to 6 % above it here. The schedule
  // does better than the single gain on both models.
  const Eigen::MatrixXd linear = reference(kWorstLeanRow);
  std::printf("linear model (SciPy): scheduled %.4f deg, single gain %.4f deg\n", linear(0, 0), linear(0, 1));
  EXPECT_NEAR(scheduled.worst_lean / degree / linear(0, 0), 1, 0.08);
  EXPECT_NEAR(single.worst_lean / degree / linear(0, 1), 1, 0.08);
  EXPECT_LT(scheduled.worst_lean, single.worst_lean);
  EXPECT_LT(linear(0, 0), linear(0, 1));
}

}  // namespace bicycle_scheduled
}  // namespace rigflow::testing
