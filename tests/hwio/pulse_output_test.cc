// hwio/pulse_output.*: an ESC's throttle and a steering servo's angle as pulse widths, limited
// and quantised to timer ticks. References are the devices' equations evaluated here.
#include <gtest/gtest.h>

#include <numbers>

#include "framework/block_evaluator.h"
#include "hwio/pulse_output.h"
#include "tests/hwio/hwio_block_support.h"

namespace rigflow::hwio {
namespace {

TEST(PulseOutput, EscMapsThrottleToPulseWidth) {
  auto esc = make_esc_output(1e-3, 2e-3, 1e-6, 2e-3);
  BlockEvaluator evaluator(*esc);
  hit(evaluator, 0.25);
  EXPECT_NEAR(hit(evaluator, 1.7), 0.25, 1e-12);  // 1.25 ms is exactly 1250 ticks
  EXPECT_NEAR(hit(evaluator, -0.5), 1.0, 1e-12);  // clipped at full throttle
  EXPECT_NEAR(hit(evaluator, 0.0), 0.0, 1e-12);   // clipped at zero
  EXPECT_THROW(make_esc_output(2e-3, 1e-3, 1e-6, 1e-3), std::invalid_argument);
}

TEST(PulseOutput, SteeringLimitsTravelAndQuantisesToTimerTicks) {
  const double per_radian = 0.5e-3 / (std::numbers::pi / 4);
  auto servo = make_steering_output(0.5, 1.5e-3, per_radian, 1e-6, 1e-3);
  BlockEvaluator evaluator(*servo);
  hit(evaluator, 0.9);
  EXPECT_NEAR(hit(evaluator, 0.1), 0.5, 1e-6 / per_radian / 2 + 1e-12);
  EXPECT_NEAR(hit(evaluator, 0.0), 0.1, 1e-6 / per_radian / 2 + 1e-12);
}

}  // namespace
}  // namespace rigflow::hwio
