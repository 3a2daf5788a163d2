// The backlash block against closed forms, driven by a triangle u = t up to t = 2, then 4 - t,
// with width w = 1 (edges at out ± 0.5) and time constant tau = 0.01, the output starting at 0:
//  - in the band until u - 0.5 reaches 0: engaged at t0 = 0.5;
//  - pushed up, g = u - 0.5 - y obeys g' = 1 - g / tau from g(t0) = 0: g = tau (1 - e^(-(t - t0)/tau)),
//    y = u - 0.5 - g;
//  - at t = 2 the input turns back: g' = -1 - g / tau from g(2) = g2, so
//    g = -tau + (g2 + tau) e^(-(t - 2)/tau), which is 0 at t_r = 2 + tau ln((g2 + tau) / tau): released,
//    the output holds y_r = u(t_r) - 0.5;
//  - in the band until u + 0.5 falls to y_r: t_d = 4.5 - y_r;
//  - pushed down, h = u + 0.5 - y obeys h' = -1 - h / tau from 0: h = -tau (1 - e^(-(t - t_d)/tau)).
#include "blocks/math/backlash.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Backlash, FollowsATriangleThroughTheBandAtTheClosedFormTimes) {
  auto compiled = compile_text(R"(
rigflow: 1
name: backlash_triangle
blocks:
  u: {type: repeating_sequence, times: [0, 2, 4], values: [0, 2, 0]}
  b: {type: backlash, width: 1, time_constant: 0.01}
wires: [u.out -> b.in]
log: [u.out, b.out]
simulation:
  t_end: 3.9
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  const double tau = 0.01, t0 = 0.5;
  const double g2 = tau * (1 - std::exp(-(2 - t0) / tau));
  const double t_r = 2 + tau * std::log((g2 + tau) / tau);
  const double y_r = (4 - t_r) - 0.5;
  const double t_d = 4.5 - y_r;
  expect_events_near(events, {t0, 2.0, t_r, t_d}, 1e-8);

  const auto exact = [&](double t) {
    const double u = t <= 2 ? t : 4 - t;
    if (t <= t0) return 0.0;
    if (t <= 2) return u - 0.5 - tau * (1 - std::exp(-(t - t0) / tau));
    if (t <= t_r) return u - 0.5 - (-tau + (g2 + tau) * std::exp(-(t - 2) / tau));
    if (t <= t_d) return y_r;
    return u + 0.5 + tau * (1 - std::exp(-(t - t_d) / tau));
  };
  const auto out = table.series("b.out[0]");
  for (int r = 0; r < table.rows(); ++r)
    EXPECT_NEAR(out[r], exact(table.times()[r]), 1e-7) << "t = " << table.times()[r];
}

TEST(Backlash, ModesFromWhereTheInputStandsInTheBand) {
  Backlash block(1.0, 0.1, 0.0);
  block.resolve_widths({3});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.7, -0.6, 0.2}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], Backlash::kPushedUp);
  EXPECT_EQ(evaluator.modes()[1], Backlash::kPushedDown);
  EXPECT_EQ(evaluator.modes()[2], Backlash::kInBand);
  const Eigen::VectorXd dy = evaluator.derivatives();
  EXPECT_NEAR(dy[0], (0.7 - 0.5) / 0.1, 1e-12);
  EXPECT_NEAR(dy[1], (-0.6 + 0.5) / 0.1, 1e-12);
  EXPECT_EQ(dy[2], 0.0);
  evaluator.fire_zero_crossing(0, -1);  // the input turned back inside the band
  EXPECT_EQ(evaluator.modes()[0], Backlash::kInBand);
  evaluator.fire_zero_crossing(5, -1);  // reached the lower edge
  EXPECT_EQ(evaluator.modes()[2], Backlash::kPushedDown);
}

TEST(Backlash, RefusesANegativeWidth) {
  EXPECT_THROW(Backlash(-1.0, 0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(Backlash(1.0, 0.0, 0.0), std::invalid_argument);
  const std::string error = load_error("rigflow: 1\nname: b\nblocks:\n  b: {type: backlash, width: -2}\n");
  EXPECT_NE(error.find("test.yaml:4:"), std::string::npos) << error;
  EXPECT_NE(error.find("'width' must not be negative"), std::string::npos) << error;
  EXPECT_NE(load_error("rigflow: 1\nname: b\nblocks:\n  b: {type: backlash}\n").find("'width' is required"),
            std::string::npos);
}

}  // namespace
}  // namespace rigflow::testing
