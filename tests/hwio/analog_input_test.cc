// hwio/analog_input.*: clipping to the converter's range and quantisation, and refused
// resolutions. The reference is the converter's equation evaluated here.
#include <gtest/gtest.h>

#include "framework/block_evaluator.h"
#include "hwio/analog_input.h"
#include "tests/hwio/hwio_block_support.h"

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

}  // namespace
}  // namespace rigflow::hwio
