// hwio/motor_voltage_output.*: the voltage limited, quantised to the converter's steps and
// sent one sample later. The reference is the converter's equation evaluated here.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/block_evaluator.h"
#include "hwio/motor_voltage_output.h"
#include "tests/hwio/hwio_block_support.h"

namespace rigflow::hwio {
namespace {

TEST(MotorVoltageOutput, LimitsQuantisesAndLags) {
  MotorVoltageOutput motor(12.0, 1000, 1e-3);
  BlockEvaluator evaluator(motor);
  hit(evaluator, 20.0);
  EXPECT_DOUBLE_EQ(hit(evaluator, 1.23456), 12.0);
  EXPECT_DOUBLE_EQ(hit(evaluator, 0), std::round(1.23456 / 12.0 * 1000) * 12.0 / 1000);
}

}  // namespace
}  // namespace rigflow::hwio
