// The lookup_table block: exact values at and between breakpoints for each interpolation and
// each rule outside the ends, the 2-D bilinear cell, and a ramp through a table whose located
// events and integral are compared with the breakpoint times and trapezoid areas.
#include "blocks/math/lookup_table.h"

#include <array>
#include <cmath>
#include <tuple>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

double look_up(LookupTable& block, double u) {
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({u}));
  evaluator.update_modes();
  return evaluator.output(0)[0];
}

struct Case {
  double in, out;
};

void expect_table(Interpolation interpolation, bool extrapolate, std::initializer_list<Case> cases) {
  // Breakpoints 0, 1, 3 with values 10, 20, 0.
  for (const Case& c : cases) {
    LookupTable block(vec({0.0, 1.0, 3.0}), vec({10.0, 20.0, 0.0}), interpolation, extrapolate);
    EXPECT_NEAR(look_up(block, c.in), c.out, 1e-12) << "in = " << c.in;
  }
}

TEST(LookupTable, LinearClipped) {
  expect_table(Interpolation::kLinear, false,
               {{-5, 10}, {0, 10}, {0.25, 12.5}, {1, 20}, {2, 10}, {2.5, 5}, {3, 0}, {7, 0}});
}

TEST(LookupTable, LinearExtrapolated) {
  // Below 0 the first segment's slope 10 continues; above 3 the last one's, -10.
  expect_table(Interpolation::kLinear, true, {{-1, 0}, {0.5, 15}, {2, 10}, {4, -10}});
}

TEST(LookupTable, Previous) {
  expect_table(Interpolation::kPrevious, false, {{-1, 10}, {0, 10}, {0.99, 10}, {1, 20}, {2.9, 20}, {3, 0}, {9, 0}});
}

TEST(LookupTable, Nearest) {
  // Midpoints at 0.5 and 2.
  expect_table(Interpolation::kNearest, false, {{-1, 10}, {0.49, 10}, {0.51, 20}, {1.99, 20}, {2.01, 0}, {5, 0}});
}

TEST(LookupTable, TwoDimensionalIsBilinearInItsCell) {
  // table(r, c) = 1 + 2 r + 3 c + r c at the breakpoints; bilinear interpolation reproduces it
  // exactly inside, since it is bilinear itself.
  const Eigen::VectorXd rows = vec({0.0, 1.0, 2.0}), columns = vec({-1.0, 0.5, 4.0});
  Eigen::MatrixXd table(3, 3);
  const auto f = [](double r, double c) { return 1 + 2 * r + 3 * c + r * c; };
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) table(i, j) = f(rows[i], columns[j]);
  LookupTable block(rows, columns, table, Interpolation::kLinear, false);
  BlockEvaluator evaluator(block);
  for (const auto& [r, c] : {std::pair{0.3, -0.2}, std::pair{1.5, 3.0}, std::pair{2.0, 4.0}, std::pair{0.0, 0.5}}) {
    evaluator.set_input(0, vec({r}));
    evaluator.set_input(1, vec({c}));
    evaluator.update_modes();
    EXPECT_NEAR(evaluator.output(0)[0], f(r, c), 1e-12) << r << ", " << c;
  }
  // Clipped outside: (3, -5) reads the corner (2, -1).
  evaluator.set_input(0, vec({3.0}));
  evaluator.set_input(1, vec({-5.0}));
  evaluator.update_modes();
  EXPECT_NEAR(evaluator.output(0)[0], f(2.0, -1.0), 1e-12);
}

TEST(LookupTable, ARampCrossesTheBreakpointsAsEvents) {
  // in = t - 0.5 through breakpoints 0, 1, 3 (values 10, 20, 0): events at t = 0.5, 1.5, 3.5.
  auto compiled = compile_text(R"(
rigflow: 1
name: table_ramp
blocks:
  t: {type: clock}
  shift: {type: constant, value: 0.5}
  in: {type: sum, signs: "+-"}
  table: {type: lookup_table, breakpoints: [0, 1, 3], table: [10, 20, 0]}
  area: {type: integrator, x0: 0}
wires: [t.out -> in.in0, shift.out -> in.in1, in.out -> table.in, table.out -> area.in]
log: [area.out]
simulation:
  t_end: 4
  dt_out: 0.25
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  expect_events_near(events, {0.5, 1.5, 3.5}, 1e-9);
  // The area under the clipped, interpolated table as a function of u = t - 0.5.
  const auto area_to = [](double u) {
    if (u <= 0) return 10.0 * (u + 0.5);
    double a = 5.0;  // 10 for the first half second
    if (u <= 1) return a + u * (10 + (10 + 10 * u)) / 2;
    a += 15.0;
    if (u <= 3) return a + (u - 1) * (20 + (20 - 10 * (u - 1))) / 2;
    return a + 20.0;  // then 0
  };
  const auto area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r)
    EXPECT_NEAR(area[r], area_to(table.times()[r] - 0.5), 1e-8) << "t = " << table.times()[r];
}

// A ramp 2 t that starts exactly on the first breakpoint: out = 4 t up to t = 0.5 (in = 1), then
// 2 (the held end value). Its crossing function was exactly 0 at the start, which CVODE does not
// report, so the table stayed at its first value.
TEST(LookupTable, AnInputStartingOnABreakpointLeavesIt) {
  auto compiled = compile_text(R"(
rigflow: 1
name: on_edge
blocks:
  u: {type: ramp, slope: 2}
  k: {type: lookup_table, breakpoints: [0, 1, 2], table: [0, 2, 2]}
wires: [u.out -> k.in]
log: [k.out]
simulation: {t_end: 1.5, dt_out: 0.25, solver: {method: bdf, rtol: 1e-10, atol: 1e-12}}
)");
  const ResultTable table = simulate(*compiled);
  const auto out = table.series("k.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(out[r], t < 0.5 ? 4 * t : 2.0, 1e-9) << "t = " << t;
  }
}

TEST(LookupTable, RefusesBreakpointsThatDoNotIncrease) {
  EXPECT_THROW(LookupTable(vec({0.0, 1.0, 1.0}), vec({1, 2, 3}), Interpolation::kLinear, false), std::invalid_argument);
  EXPECT_THROW(LookupTable(vec({0.0, 1.0}), vec({1, 2, 3}), Interpolation::kLinear, false), std::invalid_argument);
  EXPECT_NE(load_error("rigflow: 1\nname: l\nblocks:\n  l: {type: lookup_table, breakpoints: [0, 1], table: [1, 2], "
                       "interpolation: nearest, outside: extrapolate}\n")
                .find("needs linear interpolation"),
            std::string::npos);
}

// A vector per breakpoint: each element interpolated along the one scalar input.
TEST(LookupTable, VectorValuedTableInterpolatesEveryElement) {
  Eigen::MatrixXd table(3, 2);
  table << 10, -1, 20, -2, 0, 4;  // rows at breakpoints 0, 1, 3
  for (const auto& [in, first, second] :
       std::initializer_list<std::tuple<double, double, double>>{{-1, 10, -1}, {0.25, 12.5, -1.25}, {2, 10, 1}, {5, 0, 4}}) {
    LookupTable block(vec({0.0, 1.0, 3.0}), table, Interpolation::kLinear, false);
    block.resolve_widths({1});
    ASSERT_EQ(block.outputs()[0].width, 2);
    BlockEvaluator evaluator(block);
    evaluator.set_input(0, vec({in}));
    evaluator.update_modes();
    EXPECT_NEAR(evaluator.output(0)[0], first, 1e-12) << "in = " << in;
    EXPECT_NEAR(evaluator.output(0)[1], second, 1e-12) << "in = " << in;
  }
}

// rows_from: the rows are the gains of LQR designs, here of the double integrator x1' = x2,
// x2' = u with Q = diag(q, 0), R = 1, whose gain is K = [sqrt(q), sqrt(2 sqrt(q))] (the CARE
// solved by hand: P12 = sqrt(q), P22 = sqrt(2 sqrt(q)), K = B^T P). A ramp from 1 to 3 in the
// scheduling input passes the breakpoints 1, 2, 3 (q = 1, 4, 16).
TEST(LookupTable, RowsFromFillsTheTableWithDesignedGains) {
  auto compiled = compile_text(R"(
rigflow: 1
name: schedule
blocks:
  x: {type: constant, value: [0, 0]}
  k1: {type: lqr, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [1, 0], R: 1}
  k2: {type: lqr, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [4, 0], R: 1}
  k3: {type: lqr, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [16, 0], R: 1}
  s: {type: ramp, slope: 1, initial_value: 1}
  gains: {type: lookup_table, breakpoints: [1, 2, 3], rows_from: [k1, k2, k3], width: 2}
wires: [x.out -> k1.x, x.out -> k2.x, x.out -> k3.x, s.out -> gains.in]
log: [gains.out]
simulation: {t_end: 2, dt_out: 0.25}
)");
  const ResultTable table = simulate(*compiled);
  const auto k0 = table.series("gains.out[0]"), k1 = table.series("gains.out[1]");
  const auto gain = [](double q) { return std::array<double, 2>{std::sqrt(q), std::sqrt(2 * std::sqrt(q))}; };
  for (int r = 0; r < table.rows(); ++r) {
    const double s = 1 + table.times()[r];
    const int j = s < 2 ? 0 : 1;
    const double w = s - (1 + j);
    const auto lo = gain(j == 0 ? 1 : 4), hi = gain(j == 0 ? 4 : 16);
    EXPECT_NEAR(k0[r], (1 - w) * lo[0] + w * hi[0], 1e-9) << "s = " << s;
    EXPECT_NEAR(k1[r], (1 - w) * lo[1] + w * hi[1], 1e-9) << "s = " << s;
  }
}

TEST(LookupTable, RefusesABadGainSchedule) {
  const std::string head = "rigflow: 1\nname: l\nblocks:\n  x: {type: constant, value: [0, 0]}\n"
                           "  k: {type: lqr, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [1, 0], R: 1}\n  l: {type: lookup_table, ";
  const std::string tail = "}\n  s: {type: constant, value: 0}\nwires: [x.out -> k.x, s.out -> l.in]\n";
  std::string error = load_error(head + "breakpoints: [0, 1], rows_from: [k], width: 2" + tail);
  EXPECT_NE(error.find("'rows_from' names 1 blocks but 'breakpoints' has 2"), std::string::npos) << error;
  EXPECT_NE(error.find("test.yaml:6:"), std::string::npos) << error;
  error = load_error(head + "breakpoints: [0, 1], rows_from: [k, k], width: 3" + tail);
  EXPECT_NE(error.find("the gain of 'k' is 1x2, 2 values, but 'width' is 3"), std::string::npos) << error;
  EXPECT_NE(error.find("test.yaml:6:3"), std::string::npos) << error;
  error = load_error(head + "breakpoints: [0, 1], rows_from: [k, x], width: 2" + tail);
  EXPECT_NE(error.find("state feedback whose gain fills a row"), std::string::npos) << error;
  error = load_error(head + "breakpoints: [0, 1], rows_from: [k, nothing], width: 2" + tail);
  EXPECT_NE(error.find("nothing"), std::string::npos) << error;
  error = load_error(head + "breakpoints: [0, 1], rows_from: [k, k]" + tail);
  EXPECT_NE(error.find("'rows_from' needs 'width'"), std::string::npos) << error;
  error = load_error(head + "breakpoints: [0, 1], table: [[1, 2], [3, 4]], width: 2" + tail);
  EXPECT_NE(error.find("'width' goes with 'rows_from'"), std::string::npos) << error;
  error = load_error(head + "breakpoints: [0, 1, 2], table: [[1, 2], [3, 4]]" + tail);
  EXPECT_NE(error.find("'table' has 2 rows but 'breakpoints' has 3 (one row per breakpoint)"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigflow::testing
