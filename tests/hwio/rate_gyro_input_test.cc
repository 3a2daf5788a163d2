// hwio/rate_gyro_input.*: saturation at the range, rounding to counts, and seeded noise of the
// given spread. References are the gyro's defining equations evaluated here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "framework/block_evaluator.h"
#include "hwio/rate_gyro_input.h"
#include "tests/hwio/hwio_block_support.h"

namespace rigflow::hwio {
namespace {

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

}  // namespace
}  // namespace rigflow::hwio
