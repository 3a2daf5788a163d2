// hwio blocks offline: quantisation, saturation, one-sample delay, seeded noise, and the
// pass-through on the rig. References are the devices' defining equations evaluated here.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "framework/block_evaluator.h"
#include "hwio/analog_input.h"
#include "hwio/enable_input.h"
#include "hwio/encoder_input.h"
#include "hwio/motor_voltage_output.h"
#include "hwio/pulse_output.h"
#include "hwio/rate_gyro_input.h"
#include "hwio/register.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace {

// One sample hit: outputs from the previous sample, then the new sample is taken.
double hit(BlockEvaluator& evaluator, double input) {
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, input));
  const double out = evaluator.output(0)[0];
  evaluator.update_discrete_state();
  return out;
}

TEST(EncoderInput, QuantisesToCountsAndLagsOneSample) {
  EncoderInput encoder(1024, 3.0, 1, 0.0, 1e-3);
  EXPECT_FALSE(encoder.has_direct_feedthrough(0, 0));
  BlockEvaluator evaluator(encoder);
  const double count = 2 * std::numbers::pi / (1024 * 3.0);
  EXPECT_EQ(hit(evaluator, 0.5), 0.0);  // nothing sampled yet
  const double first = hit(evaluator, 0.7);
  EXPECT_DOUBLE_EQ(first, std::floor(0.5 / count) * count);  // the previous sample, quantised
  EXPECT_LE(0.5 - first, count);
  EXPECT_GE(0.5 - first, 0.0);
  EXPECT_DOUBLE_EQ(hit(evaluator, 0.0), std::floor(0.7 / count) * count);
}

TEST(EncoderInput, SignAndOffsetInvertEachOther) {
  EncoderInput encoder(4096, 1.0, -1, 0.25, 1e-3);
  BlockEvaluator evaluator(encoder);
  hit(evaluator, -1.3);
  EXPECT_NEAR(hit(evaluator, 0), -1.3, 2 * std::numbers::pi / 4096);
  EXPECT_THROW(EncoderInput(0, 1, 1, 0, 1e-3), std::invalid_argument);
  EXPECT_THROW(EncoderInput(100, 1, 2, 0, 1e-3), std::invalid_argument);
  EXPECT_THROW(EncoderInput(100, 1, 1, 0, 0), std::invalid_argument);
}

TEST(RateGyroInput, SaturatesAtItsRange) {
  const double range = 100 * std::numbers::pi / 180;  // CRS03-02: +-100 deg/s
  RateGyroInput gyro(range / 2048, 2048, range, 1e-3);
  BlockEvaluator evaluator(gyro);
  hit(evaluator, 5.0);
  EXPECT_NEAR(hit(evaluator, -0.3), range, 1e-12);
  EXPECT_NEAR(hit(evaluator, 0), -0.3, range / 2048 / 2 + 1e-15);  // rounding: half a count
}

TEST(RateGyroInput, SeededNoiseHasTheGivenSpreadAndRepeats) {
  const double scale = 0.001;
  auto run = [&](std::uint64_t seed) {
    RateGyroInput gyro(scale, 0, 10, 1e-3, 4.0, seed);
    BlockEvaluator evaluator(gyro);
    std::vector<double> out;
    for (int k = 0; k < 20000; ++k) out.push_back(hit(evaluator, 0.0));
    return out;
  };
  const auto a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double sum = 0, squares = 0;
  for (size_t k = 1; k < a.size(); ++k) {
    sum += a[k] / scale;
    squares += (a[k] / scale) * (a[k] / scale);
  }
  const double n = static_cast<double>(a.size() - 1);
  const double mean = sum / n, spread = std::sqrt(squares / n - mean * mean);
  // Rounding adds a uniform error of variance 1/12 count^2.
  EXPECT_NEAR(spread, std::sqrt(16.0 + 1.0 / 12.0), 0.1);
  EXPECT_NEAR(mean, 0.0, 0.1);
}

TEST(MotorVoltageOutput, LimitsQuantisesAndLags) {
  MotorVoltageOutput motor(12.0, 1000, 1e-3);
  BlockEvaluator evaluator(motor);
  hit(evaluator, 20.0);
  EXPECT_DOUBLE_EQ(hit(evaluator, 1.23456), 12.0);
  EXPECT_DOUBLE_EQ(hit(evaluator, 0), std::round(1.23456 / 12.0 * 1000) * 12.0 / 1000);
}

TEST(HardwareBlock, PassesThroughOnTheRig) {
  RateGyroInput gyro(0.01, 0, 1.0, 1e-3, 0.0, 1, Placement::kOnRig);
  BlockEvaluator evaluator(gyro);
  EXPECT_DOUBLE_EQ(hit(evaluator, 5.0), 5.0);  // the hardware saturates, not the model
}

TEST(HwioRegistry, BlocksLoadFromYamlWithUnits) {
  BlockRegistry registry;
  register_standard_blocks(registry);
  register_hwio_blocks(registry);
  auto compiled = std::make_unique<CompiledDiagram>(build_diagram(
      load_diagram_text("rigflow: 1\nname: t\nblocks:\n  a: {type: constant, value: 1}\n"
                        "  gyro: {type: rate_gyro_input, scale: 0.05 deg/s, range: 100 deg/s, period: 1 ms}\n"
                        "wires: [a.out -> gyro.rate]\n",
                        "t.yaml"),
      registry));
  EXPECT_EQ(compiled->sample_times().size(), 1u);
  EXPECT_DOUBLE_EQ(compiled->sample_times()[0].period, 1e-3);
  try {
    build_diagram(load_diagram_text("rigflow: 1\nname: t\nblocks:\n  a: {type: constant, value: 1}\n"
                                    "  e: {type: encoder_input, counts_per_revolution: -5, period: 1 ms}\n"
                                    "wires: [a.out -> e.angle]\n",
                                    "t.yaml"),
                  registry);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:5:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("counts_per_revolution"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigflow::hwio

namespace rigflow::hwio {
namespace {

TEST(AnalogInput, ClipsToTheConverterRangeAndQuantises) {
  AnalogInput adc(3.3 / 4095, 0.0, 12, 1e-3);
  BlockEvaluator evaluator(adc);
  hit(evaluator, 5.0);
  EXPECT_DOUBLE_EQ(hit(evaluator, -1.0), 3.3);  // full scale
  EXPECT_DOUBLE_EQ(hit(evaluator, 1.0), 0.0);    // clipped at count 0
  EXPECT_NEAR(hit(evaluator, 0), 1.0, 3.3 / 4095 / 2);
  EXPECT_THROW(AnalogInput(1, 0, 40, 1e-3), std::invalid_argument);
}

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

TEST(EnableInput, FailSafeByDefault) {
  EnableInput estop(true, 1e-3);
  BlockEvaluator evaluator(estop);
  EXPECT_EQ(hit(evaluator, 1.0), 0.0);  // before the first sample: stopped
  EXPECT_EQ(hit(evaluator, 0.0), 1.0);  // high level: run
  EXPECT_EQ(hit(evaluator, 1.0), 0.0);  // low level (pressed, or a broken wire): stop
  EnableInput inverted(false, 1e-3);
  BlockEvaluator other(inverted);
  hit(other, 0.0);
  EXPECT_EQ(hit(other, 0.0), 1.0);
}

}  // namespace
}  // namespace rigflow::hwio
