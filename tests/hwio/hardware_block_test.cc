// hwio/hardware_block.*: on the rig a hardware block passes its input through (the hardware,
// not the model, quantises and saturates).
#include <gtest/gtest.h>

#include "framework/block_evaluator.h"
#include "hwio/rate_gyro_input.h"
#include "tests/hwio/hwio_block_support.h"

namespace rigflow::hwio {
namespace {

TEST(HardwareBlock, PassesThroughOnTheRig) {
  RateGyroInput gyro(0.01, 0, 1.0, 1e-3, 0.0, 1, Placement::kOnRig);
  BlockEvaluator evaluator(gyro);
  EXPECT_DOUBLE_EQ(hit(evaluator, 5.0), 5.0);  // the hardware saturates, not the model
}

}  // namespace
}  // namespace rigflow::hwio
