// hwio/hardware_block.* sensor models (SensorModel), through the three sensor blocks: white noise
// from a density, a constant and a drifting bias, a delay of several samples, quantisation, and
// replay. References are the model's defining equations and the statistics of Gaussian noise,
// evaluated here; the bounds are derived in each test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "framework/block_evaluator.h"
#include "hwio/analog_input.h"
#include "hwio/encoder_input.h"
#include "hwio/rate_gyro_input.h"
#include "hwio/register.h"
#include "tests/hwio/hwio_block_support.h"
#include "tests/support/test_support.h"

namespace rigflow::hwio {
namespace sensor_model_test {

constexpr double kPeriod = 1e-3;

// A gyro whose count (1e-6 rad/s) is far below the effects measured, with a wide range.
RateGyroInput fine_gyro(const SensorModel& model, std::uint64_t seed) {
  return RateGyroInput(1e-6, 0, 1e3, kPeriod, 0.0, seed, Placement::kModel, model);
}

TEST(SensorModel, WhiteNoiseHasTheStandardDeviationOfItsDensity) {
  SensorModel model;
  model.noise_density = 0.01;  // rad/s/sqrt(Hz)
  RateGyroInput gyro = fine_gyro(model, 3);
  BlockEvaluator evaluator(gyro);
  const int n = 40000;
  hit(evaluator, 0.0);  // the first output is the initial (empty) sample
  double sum = 0, squares = 0;
  for (int k = 0; k < n; ++k) {
    const double out = hit(evaluator, 0.0);
    sum += out;
    squares += out * out;
  }
  const double mean = sum / n, spread = std::sqrt(squares / n - mean * mean);
  const double sigma = 0.01 / std::sqrt(kPeriod);  // 0.316 rad/s
  // The sample standard deviation of N normal draws has a standard error sigma / sqrt(2N);
  // five of them bound it (rounding to 1e-6 adds a variance of 1e-12 / 12, negligible).
  EXPECT_NEAR(spread, sigma, 5 * sigma / std::sqrt(2.0 * n));
  EXPECT_NEAR(mean, 0.0, 5 * sigma / std::sqrt(n));
}

TEST(SensorModel, DriftingBiasVarianceGrowsLinearlyWithTime) {
  SensorModel model;
  model.bias_drift = 0.2;  // rad/s/s/sqrt(Hz): variance drift^2 t = 0.04 (rad/s)^2 per second
  const int seeds = 500, steps = 1000;
  std::vector<double> at_quarter, at_end;
  for (int seed = 1; seed <= seeds; ++seed) {
    RateGyroInput gyro = fine_gyro(model, static_cast<std::uint64_t>(seed));
    BlockEvaluator evaluator(gyro);
    // The output at hit k is the sample of hit k - 1, taken with the bias after k - 1 steps.
    for (int k = 0; k <= steps + 1; ++k) {
      const double out = hit(evaluator, 0.0);
      if (k == steps / 4 + 1) at_quarter.push_back(out);
      if (k == steps + 1) at_end.push_back(out);
    }
  }
  const auto variance = [](const std::vector<double>& x) {
    double s = 0;
    for (double v : x) s += v * v;  // the mean is known to be 0 (the bias starts at 0)
    return s / static_cast<double>(x.size());
  };
  // A variance estimated from M normal draws of known mean has relative standard error
  // sqrt(2 / M) (6.3 % for 500); four of them bound it.
  const double tolerance = 4 * std::sqrt(2.0 / seeds);
  const double expected_quarter = 0.04 * (steps / 4) * kPeriod, expected_end = 0.04 * steps * kPeriod;
  EXPECT_NEAR(variance(at_quarter) / expected_quarter, 1.0, tolerance);
  EXPECT_NEAR(variance(at_end) / expected_end, 1.0, tolerance);
}

TEST(SensorModel, DelaysARampByExactlyItsSamples) {
  for (int delay : {1, 2, 5}) {
    SensorModel model;
    model.delay = delay;
    AnalogInput adc(1.0, 0.0, 16, kPeriod, 0.0, 1, Placement::kModel, model);  // counts = the value
    BlockEvaluator evaluator(adc);
    for (int k = 0; k < 40; ++k) EXPECT_EQ(hit(evaluator, 10.0 + k), k < delay ? 0.0 : 10.0 + k - delay) << delay;
  }
}

TEST(SensorModel, ConstantBiasIsAddedBeforeQuantisation) {
  SensorModel model;
  model.bias = 0.0123;  // rad/s
  const double scale = 0.005;
  RateGyroInput gyro(scale, 100, 1.0, kPeriod, 0.0, 1, Placement::kModel, model);
  BlockEvaluator evaluator(gyro);
  hit(evaluator, 0.0);
  for (double rate : {-0.3, -0.0011, 0.0, 0.0202, 0.7, 2.0}) {
    const double expected = std::round(std::clamp(rate + 0.0123, -1.0, 1.0) / scale) * scale;
    hit(evaluator, rate);
    EXPECT_NEAR(evaluator.output(0)[0], expected, 1e-12) << rate;
  }
}

TEST(SensorModel, EncoderQuantisesTheBiasedAngleToWholeCounts) {
  SensorModel model;
  model.bias = 0.01;  // rad
  EncoderInput encoder(1000, 1.0, 1, 0.0, kPeriod, 0.0, 1, Placement::kModel, model);
  BlockEvaluator evaluator(encoder);
  const double q = 2 * M_PI / 1000;
  hit(evaluator, 0.0);
  for (double angle : {-0.5, 0.0, 0.0028, 1.234}) {
    hit(evaluator, angle);
    EXPECT_NEAR(evaluator.output(0)[0], std::floor((angle + 0.01) / q) * q, 1e-12) << angle;
  }
}

TEST(SensorModel, SameSeedReplaysTheSameMeasurements) {
  SensorModel model;
  model.noise_density = 0.003;
  model.bias = 0.05;
  model.bias_drift = 0.01;
  model.delay = 2;
  const auto run = [&](std::uint64_t seed) {
    RateGyroInput gyro(1e-4, 0, 5.0, kPeriod, 1.0, seed, Placement::kModel, model);
    BlockEvaluator evaluator(gyro);
    std::vector<double> out;
    for (int k = 0; k < 2000; ++k) out.push_back(hit(evaluator, std::sin(0.01 * k)));
    return out;
  };
  EXPECT_EQ(run(11), run(11));
  EXPECT_NE(run(11), run(12));
}

TEST(SensorModel, OnTheRigTheSensorPassesThrough) {
  SensorModel model;
  model.bias = 0.3;
  model.delay = 4;
  RateGyroInput gyro(0.01, 0, 1.0, kPeriod, 0.0, 1, Placement::kOnRig, model);
  BlockEvaluator evaluator(gyro);
  EXPECT_DOUBLE_EQ(hit(evaluator, 0.25), 0.25);
}

TEST(SensorModel, LoadsFromYamlWithTheBiasInTheUnitOfThePort) {
  Diagram diagram = build_diagram(
      load_diagram_text("rigflow: 1\nname: t\nblocks:\n  rate: {type: constant, value: 0}\n"
                        "  gyro: {type: rate_gyro_input, scale: 1e-6, range: 10, period: 1 ms, bias: 1 deg/s, delay: 2}\n"
                        "wires: [rate.out -> gyro.rate]\n",
                        "t.yaml"),
      standard_and_hwio_registry());
  const Block& gyro = diagram.block(diagram.block_index("gyro"));
  EXPECT_EQ(gyro.num_discrete_states(), 4);  // two raw samples, the counter and the bias
  BlockEvaluator evaluator(gyro);
  EXPECT_EQ(hit(evaluator, 0.0), 0.0);
  EXPECT_EQ(hit(evaluator, 0.0), 0.0);
  EXPECT_NEAR(hit(evaluator, 0.0), M_PI / 180, 1e-6);  // 1 deg/s in rad/s, to the count
}

}  // namespace sensor_model_test
}  // namespace rigflow::hwio
