// The sine block: exact points of the wave, frequency in Hz (one period is 1/frequency), phase
// with units, and an integral compared with the analytic one.
#include "blocks/sources/sine.h"

#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

double at(Sine& block, double t) {
  BlockEvaluator evaluator(block);
  evaluator.set_time(t);
  return evaluator.output(0)[0];
}

TEST(Sine, PeaksAndZerosWhereTheWaveHasThem) {
  // 0.5 Hz, phase pi/6: the argument is pi t + pi/6, so the peak is at t = 1/3, the trough at 4/3.
  Sine block(2.0, 0.5, M_PI / 6, 1.0);
  EXPECT_NEAR(at(block, 0.0), 1.0 + 2.0 * 0.5, 1e-15);
  EXPECT_NEAR(at(block, 1.0 / 3.0), 3.0, 1e-15);
  EXPECT_NEAR(at(block, 4.0 / 3.0), -1.0, 1e-15);
  EXPECT_NEAR(at(block, 5.0 / 6.0), 1.0, 1e-15);  // argument pi: back at the bias
}

TEST(Sine, FrequencyIsInHertz) {
  Sine block(1.0, 4.0, 0.3, 0.0);
  for (double t : {0.0, 0.07, 0.19})
    EXPECT_NEAR(at(block, t), at(block, t + 0.25), 1e-12) << "one period is 1/4 s";
  EXPECT_NEAR(at(block, 0.125), -at(block, 0.0), 1e-12) << "half a period flips the sign";
}

TEST(Sine, HasNoInputsSoNoFeedthrough) {
  Sine block(1.0, 1.0, 0.0, 0.0);
  EXPECT_TRUE(block.inputs().empty());
  EXPECT_EQ(block.outputs()[0].width, 1);
}

TEST(Sine, PhaseInDegreesAndIntegral) {
  // cos(2 pi f t) with f = 0.25 Hz: its integral is sin(2 pi f t) / (2 pi f).
  ResultTable table = simulate_text(R"(
rigflow: 1
name: sine
blocks:
  c: {type: sine, amplitude: 3, frequency: 0.25 Hz, phase: 90 deg, bias: -1}
  area: {type: integrator, x0: 0}
wires: [c.out -> area.in]
log: [c.out, area.out]
simulation:
  t_end: 6
  dt_out: 0.05
  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}
)");
  const double omega = 2 * M_PI * 0.25;
  const auto c = table.series("c.out[0]"), area = table.series("area.out[0]");
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(c[r], -1.0 + 3.0 * std::cos(omega * t), 1e-12) << "t = " << t;
    // BDF's global error grows with the integral (|area| reaches 6): relative 1e-8 is plenty.
    const double exact = -t + 3.0 * std::sin(omega * t) / omega;
    EXPECT_NEAR(area[r], exact, 1e-8 * (1.0 + std::abs(exact))) << "t = " << t;
  }
}

TEST(Sine, NegativeFrequencyIsAnError) {
  const std::string error = load_error("rigflow: 1\nname: bad\nblocks:\n  s: {type: sine, frequency: -2}\n");
  EXPECT_EQ(error.rfind("test.yaml:4:3: error: block 's': 'frequency' must not be negative", 0), 0u) << error;
}

}  // namespace
}  // namespace rigflow::testing
