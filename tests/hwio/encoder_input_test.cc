// hwio/encoder_input.*: quantisation to counts, the one-sample delay, sign and offset, and
// refused parameters. References are the encoder's defining equations evaluated here.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "framework/block_evaluator.h"
#include "hwio/encoder_input.h"
#include "tests/hwio/hwio_block_support.h"

namespace rigflow::hwio {
namespace {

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

}  // namespace
}  // namespace rigflow::hwio
