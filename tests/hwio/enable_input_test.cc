// hwio/enable_input.*: an enable (e-stop) line, fail-safe: stopped before the first sample and
// whenever the level says so.
#include <gtest/gtest.h>

#include "framework/block_evaluator.h"
#include "hwio/enable_input.h"
#include "tests/hwio/hwio_block_support.h"

namespace rigflow::hwio {
namespace {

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
