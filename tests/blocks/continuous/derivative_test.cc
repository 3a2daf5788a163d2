// The derivative block against closed forms: the filtered derivative of a ramp and of a sine
// (amplitude and phase of s/(tau s + 1) at the sine's frequency), and the backward difference of
// t^2, which is exactly (2k - 1) T at sample k.
#include "blocks/continuous/derivative.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Derivative, OfARampRisesToTheSlopeWithTheFiltersTimeConstant) {
  // in = 3 t: X = 3 / (s^2 (tau s + 1)) ... out = 3 (1 - exp(-t / tau)).
  auto compiled = compile_text(R"(
rigflow: 1
name: derivative_ramp
blocks:
  t: {type: clock}
  slope: {type: gain, k: 3}
  d: {type: derivative, time_constant: 0.05}
wires: [t.out -> slope.in, slope.out -> d.in]
log: [d.out]
simulation:
  t_end: 0.5
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const ResultTable table = simulate(*compiled);
  const auto out = table.series("d.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(out[r], 3.0 * (1.0 - std::exp(-t / 0.05)), 1e-7) << "t = " << t;
  }
}

TEST(Derivative, OfASineHasTheFiltersGainAndPhase) {
  // sin(w t) through s / (tau s + 1): in steady state w / sqrt(1 + (w tau)^2) sin(w t + pi/2 - atan(w tau)),
  // plus a transient decaying as exp(-t / tau); from t = 1 (20 time constants) it is below 1e-8.
  auto compiled = compile_text(R"(
rigflow: 1
name: derivative_sine
blocks:
  u: {type: sine, frequency: 2}
  d: {type: derivative, time_constant: 0.05}
wires: [u.out -> d.in]
log: [d.out]
simulation:
  t_end: 2
  dt_out: 0.01
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const ResultTable table = simulate(*compiled);
  const double w = 2 * M_PI * 2, tau = 0.05;
  const auto out = table.series("d.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    if (t < 1.0) continue;
    EXPECT_NEAR(out[r], w / std::hypot(1.0, w * tau) * std::sin(w * t + M_PI / 2 - std::atan(w * tau)), 1e-6)
        << "t = " << t;
  }
}

TEST(Derivative, BackwardDifferenceOfASquareIsExact) {
  const double T = 0.1;
  Derivative block(0.0, T);
  block.resolve_widths({1});
  BlockEvaluator evaluator(block);
  for (int k = 0; k < 8; ++k) {
    const double t = k * T;
    evaluator.set_time(t);
    evaluator.set_input(0, vec({t * t}));
    const double out = evaluator.output(0)[0];
    if (k == 0) {
      EXPECT_EQ(out, 0.0);  // no previous sample yet
    } else {
      EXPECT_NEAR(out, (2 * k - 1) * T, 1e-12) << "k = " << k;
    }
    evaluator.update_discrete_state();
  }
}

TEST(Derivative, RefusesABadFilter) {
  EXPECT_THROW(Derivative(0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(Derivative(0.01, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
