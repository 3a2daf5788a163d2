// hwio/encoder_input.*: quantisation to counts, the one-sample delay, sign and offset, and
// refused parameters. References are the encoder's defining equations evaluated here.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <fstream>
#include <iostream>

#include "framework/block_evaluator.h"
#include "hwio/encoder_input.h"
#include "tests/hwio/hwio_block_support.h"
#include "tests/support/test_support.h"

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

// The mean reading error, in counts, of an encoder following a slow ramp: each reading (one hit
// late) against the angle it sampled. The ramp climbs 0.0137 count per sample, a step
// incommensurate with the count, over 50 counts, so the fractional parts of the count fill the
// interval evenly: the error of the floor reading is uniform on (-1, 0] (mean -1/2) and that of
// the centred one uniform on (-1/2, 1/2] (mean 0), to about one step.
double encoder_ramp_mean_error(int sign, bool centre) {
  const double counts_per_revolution = 2000, count = 2 * std::numbers::pi / counts_per_revolution;
  EncoderInput encoder(counts_per_revolution, 1.0, sign, 0.1, 1e-3, 0.0, 1, Placement::kModel, {}, centre);
  BlockEvaluator evaluator(encoder);
  const double start = 0.3, step = 0.0137 * count;
  const int samples = static_cast<int>(50 / 0.0137);
  double angle = start, error_sum = 0;
  hit(evaluator, angle);
  for (int k = 1; k <= samples; ++k) {
    const double reading = hit(evaluator, start + k * step);
    error_sum += (reading - angle) / count;
    angle = start + k * step;
  }
  return error_sum / samples;
}

TEST(EncoderInput, FloorReadingSitsHalfACountLowCentreDoesNot) {
  for (int sign : {1, -1}) {
    const double floor_bias = encoder_ramp_mean_error(sign, false), centre_bias = encoder_ramp_mean_error(sign, true);
    std::cout << "encoder ramp bias, sign " << sign << ": floor " << floor_bias << " count, centre " << centre_bias
              << " count\n";
    // A sign of -1 counts the other way: floor then rounds the reversed angle down, so the
    // physical reading sits half a count high.
    EXPECT_NEAR(floor_bias, -0.5 * sign, 0.01);
    EXPECT_NEAR(centre_bias, 0.0, 0.01);
  }
}

TEST(EncoderInput, CentreIsReadFromYamlAndShiftsHalfACount) {
  const std::string path = ::testing::TempDir() + "/encoder_centre_test.yaml";
  const auto reading = [&](const std::string& centre) {
    std::ofstream(path) << "rigflow: 1\nname: t\nsimulation: {t_end: 0.0105, dt_out: 0.0105}\nblocks:\n"
                           "  a: {type: constant, value: 0.01}\n"
                           "  e: {type: encoder_input, counts_per_revolution: 100, period: 1 ms"
                        << centre << "}\nwires: [a.out -> e.angle]\nlog: [e.out]\n";
    const ResultTable table = rigflow::testing::simulate(*rigflow::testing::compile_file_with_hwio(path));
    return table.series("e.out[0]").back();
  };
  const double count = 2 * std::numbers::pi / 100;  // 0.01 rad is count 0 of 0.0628 rad
  EXPECT_DOUBLE_EQ(reading(""), 0.0);
  EXPECT_DOUBLE_EQ(reading(", centre: false"), 0.0);
  EXPECT_DOUBLE_EQ(reading(", centre: true"), 0.5 * count);
  EXPECT_THROW(reading(", centre: maybe"), UserError);
}

}  // namespace
}  // namespace rigflow::hwio
