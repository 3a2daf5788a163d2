// The relay block: hysteresis per element, the live crossing for each state, and a relay-feedback
// oscillation around a first-order lag whose switching times are compared with the analytic ones.
#include "blocks/math/relay.h"

#include <cmath>
#include <vector>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Relay, KeepsItsStateBetweenTheTwoPoints) {
  Relay block(0.5, -0.5, 2.0, -3.0);
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  const auto at = [&](double u) {
    evaluator.set_input(0, vec({u}));
    evaluator.update_modes();
    return evaluator.output(0)[0];
  };
  EXPECT_EQ(at(0.0), -3.0);  // starts off inside the band
  EXPECT_EQ(at(0.6), 2.0);   // past the on point
  EXPECT_EQ(at(-0.4), 2.0);  // still on inside the band
  EXPECT_EQ(at(-0.6), -3.0);
  EXPECT_EQ(at(0.4), -3.0);
}

TEST(Relay, OnlyTheCrossingThatCanSwitchItIsLive) {
  Relay block(0.5, -0.5, 1.0, 0.0);
  block.resolve_widths({2});
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.0, 1.0}));
  evaluator.update_modes();  // element 0 off, element 1 on
  const Eigen::VectorXd z = evaluator.zero_crossings();
  EXPECT_EQ(z[0], -0.5);  // off: in - on_point
  EXPECT_EQ(z[1], -1.0);
  EXPECT_EQ(z[2], 1.0);
  EXPECT_EQ(z[3], 1.5);   // on: in - off_point
  evaluator.fire_zero_crossing(0, +1);
  EXPECT_EQ(evaluator.modes()[0], Relay::kOn);
  evaluator.fire_zero_crossing(3, -1);
  EXPECT_EQ(evaluator.modes()[1], Relay::kOff);
}

TEST(Relay, OscillatesAroundALagAtTheAnalyticSwitchingTimes) {
  // x' = (r - x) / tau with r = +1 while the relay is off, -1 while it is on (on at x = h, off at
  // x = -h). From x = 0: x = 1 - exp(-t / tau) reaches h at t1 = tau ln(1 / (1 - h)). Each half
  // period then runs from +-h to -+h towards -+1: x = -1 + (1 + h) exp(-s / tau) = -h after
  // s = tau ln((1 + h) / (1 - h)).
  auto compiled = compile_text(R"(
rigflow: 1
name: relay_oscillation
blocks:
  lag: {type: transfer_function, num: [1], den: [0.5, 1]}
  r: {type: relay, on_point: 0.3, off_point: -0.3, on_value: -1, off_value: 1}
wires: [lag.out -> r.in, r.out -> lag.in]
log: [lag.out, r.out]
simulation:
  t_end: 2
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const auto [table, events] = simulate_with_events(*compiled);
  const double tau = 0.5, h = 0.3;
  const double t1 = tau * std::log(1.0 / (1.0 - h)), half_period = tau * std::log((1.0 + h) / (1.0 - h));
  std::vector<double> expected;
  for (double t = t1; t < 2.0; t += half_period) expected.push_back(t);
  ASSERT_EQ(expected.size(), 6u);
  expect_events_near(events, expected, 1e-8);
}

TEST(Relay, RefusesAnOffPointAboveTheOnPoint) {
  EXPECT_THROW(Relay(0.0, 1.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_NE(load_error("rigflow: 1\nname: r\nblocks:\n  r: {type: relay, on_point: 0, off_point: 1}\n")
                .find("'off_point' must not exceed 'on_point'"),
            std::string::npos);
}

}  // namespace
}  // namespace rigflow::testing
