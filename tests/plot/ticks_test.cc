// Tick choice against hand-worked cases.
#include "framework/plot/ticks.h"

#include <gtest/gtest.h>

namespace rigflow::plot {
namespace {

TEST(NiceStep, RoundsUpToOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(nice_step(0.13), 0.2);
  EXPECT_DOUBLE_EQ(nice_step(0.2), 0.2);  // already nice (0.2 is not exact in binary)
  EXPECT_DOUBLE_EQ(nice_step(0.21), 0.5);
  EXPECT_DOUBLE_EQ(nice_step(3.0), 5.0);
  EXPECT_DOUBLE_EQ(nice_step(7.0), 10.0);
  EXPECT_DOUBLE_EQ(nice_step(1.0), 1.0);
  EXPECT_DOUBLE_EQ(nice_step(0.0011), 0.002);
  EXPECT_DOUBLE_EQ(nice_step(45.0), 50.0);
  EXPECT_DOUBLE_EQ(nice_step(1.7e-6), 2e-6);
}

TEST(NiceTicks, TimeAxisOfSixSeconds) {
  const Ticks t = nice_ticks(0, 6, 6);  // 6/6 = 1 -> step 1
  EXPECT_DOUBLE_EQ(t.step, 1.0);
  ASSERT_EQ(t.values.size(), 7u);
  for (int k = 0; k <= 6; ++k) EXPECT_DOUBLE_EQ(t.values[k], k);
  EXPECT_EQ(t.decimals, 0);
}

TEST(NiceTicks, RangeAcrossZero) {
  // 0.89 / 5 = 0.178 -> 0.2; multiples of 0.2 inside [-0.37, 0.52]: -0.2, 0, 0.2, 0.4
  const Ticks t = nice_ticks(-0.37, 0.52, 5);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  ASSERT_EQ(t.values.size(), 4u);
  EXPECT_DOUBLE_EQ(t.values[0], -0.2);
  EXPECT_EQ(t.values[1], 0.0);  // exactly zero, not 1e-17
  EXPECT_DOUBLE_EQ(t.values[2], 0.2);
  EXPECT_DOUBLE_EQ(t.values[3], 0.4);
  EXPECT_EQ(t.decimals, 1);
}

TEST(NiceTicks, EndsOnTicksAreKept) {
  // 200 / 4 = 50: -100, -50, 0, 50, 100 (both ends are multiples)
  const Ticks t = nice_ticks(-100, 100, 4);
  EXPECT_DOUBLE_EQ(t.step, 50.0);
  EXPECT_EQ(t.values, (std::vector<double>{-100, -50, 0, 50, 100}));
  // 0.6 / 3 = 0.2: 0.2, 0.4, 0.6 inside [0.1, 0.7], despite 0.1 + 0.6 rounding
  const Ticks u = nice_ticks(0.1, 0.7, 3);
  ASSERT_EQ(u.values.size(), 3u);
  EXPECT_DOUBLE_EQ(u.values[0], 0.2);
  EXPECT_DOUBLE_EQ(u.values[2], 0.6);
}

TEST(NiceTicks, SmallStepsNeedMoreDecimals) {
  const Ticks t = nice_ticks(0.001, 0.009, 4);  // 0.002 -> 0.002, 0.004, 0.006, 0.008
  EXPECT_DOUBLE_EQ(t.step, 0.002);
  EXPECT_EQ(t.values.size(), 4u);
  EXPECT_EQ(t.decimals, 3);
  EXPECT_EQ(tick_label(t.values[1], t.decimals), "0.004");
}

TEST(NiceTicks, EmptyRangeHasNoTicks) {
  EXPECT_TRUE(nice_ticks(1, 1, 5).values.empty());
  EXPECT_TRUE(nice_ticks(2, 1, 5).values.empty());
}

TEST(PaddedRange, WidensBothSidesAndHandlesConstants) {
  EXPECT_EQ(padded_range(0, 10, 0.05), (std::pair<double, double>{-0.5, 10.5}));
  const auto c = padded_range(3, 3, 0.05);
  EXPECT_DOUBLE_EQ(c.first, 2.7);
  EXPECT_DOUBLE_EQ(c.second, 3.3);
  EXPECT_EQ(padded_range(0, 0, 0.05), (std::pair<double, double>{-1, 1}));
}

TEST(TickLabel, MinusSignZeroAndScientific) {
  EXPECT_EQ(tick_label(-0.5, 1), "\u22120.5");
  EXPECT_EQ(tick_label(0.25, 2), "0.25");
  EXPECT_EQ(tick_label(-1e-17, 1), "0");
  EXPECT_EQ(tick_label(3, 0), "3");
  EXPECT_EQ(tick_label(2.5e-7, 8), "2.5e-07");
  EXPECT_EQ(tick_label(1.5e6, 0), "1.5e+06");
}

}  // namespace
}  // namespace rigflow::plot
