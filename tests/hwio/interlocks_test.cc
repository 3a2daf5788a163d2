// hwio/interlocks: the host's arming condition with its dwell and time-out, the sensor limits
// while armed, disarm_when_lost, and the saturation accounting, tick by tick on values the
// test chooses, so every tick where something must happen is known beforehand.
#include "hwio/interlocks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace rigflow::hwio {
namespace interlocks_test {

constexpr double kPeriod = 1e-3;

RigSpec rig_with(const std::string& arm_when, const std::string& extra = "") {
  return load_rig_text("rigflow_rig: 1\n"
                       "transport: {type: udp, port: 1}\n"
                       "sensors:\n"
                       "  - {channel: 0, port: \"plant.x[0]\", name: theta1, limits: [-0.5, 0.5]}\n"
                       "  - {channel: 1, port: \"plant.x[1]\", name: rate}\n"
                       "actuators:\n"
                       "  - {channel: 0, port: plant.V, limits: [-12, 12], safe: 0}\n"
                       "  - {channel: 1, port: plant.W, limits: [-1, 1], safe: 0}\n" +
                           (arm_when.empty() ? "" : "arm_when: " + arm_when + "\n") + extra,
                       "interlocks.rig.yaml");
}

const std::string kArmWhen = "{condition: \"abs(theta1) < 0.05 and abs(rate) < 0.2\", dwell: 10 ms}";

// Ticks from `first` to `last` with the same sensor values; the first tick that returns false,
// or -1.
std::int64_t feed(Interlocks& interlocks, std::int64_t first, std::int64_t last, double theta1, double rate) {
  const double values[2] = {theta1, rate};
  for (std::int64_t tick = first; tick <= last; ++tick)
    if (!interlocks.check_sensors(tick, values)) return tick;
  return -1;
}

TEST(Interlocks, WithoutArmWhenItArmsOnTheFirstTick) {
  const RigSpec rig = rig_with("");
  Interlocks interlocks(rig, kPeriod);
  EXPECT_FALSE(interlocks.armed());
  EXPECT_EQ(feed(interlocks, 0, 0, 0.3, 5.0), -1);
  EXPECT_TRUE(interlocks.armed());
  EXPECT_EQ(interlocks.armed_at_tick(), 0);
}

// 10 ms at 1 ms: it arms on the tick 10 ticks after the first one where the condition held,
// and a single tick outside starts the dwell again.
TEST(Interlocks, ArmsOnceTheConditionHeldForTheDwell) {
  const RigSpec rig = rig_with(kArmWhen);
  Interlocks interlocks(rig, kPeriod);
  EXPECT_EQ(feed(interlocks, 0, 99, 1.2, 0.0), -1);   // fallen: no time-out set, it waits
  EXPECT_EQ(feed(interlocks, 100, 105, 0.01, 0.0), -1);  // holds from tick 100 ...
  EXPECT_EQ(feed(interlocks, 106, 106, 0.01, 0.5), -1);  // ... not at 106: the rate
  EXPECT_FALSE(interlocks.armed());
  EXPECT_EQ(feed(interlocks, 107, 116, 0.01, 0.0), -1);  // holds from 107: ticks 107 .. 116
  EXPECT_FALSE(interlocks.armed());
  EXPECT_EQ(feed(interlocks, 117, 117, 0.01, 0.0), -1);  // 117 - 107 = 10 ticks = the dwell
  EXPECT_TRUE(interlocks.armed());
  EXPECT_EQ(interlocks.armed_at_tick(), 117);
}

// Periods an overrun skipped were not seen: the dwell starts again after the gap.
TEST(Interlocks, SkippedTicksRestartTheDwell) {
  const RigSpec rig = rig_with(kArmWhen);
  Interlocks interlocks(rig, kPeriod);
  EXPECT_EQ(feed(interlocks, 0, 5, 0.01, 0.0), -1);
  EXPECT_EQ(feed(interlocks, 8, 17, 0.01, 0.0), -1);  // ticks 6 and 7 skipped
  EXPECT_FALSE(interlocks.armed());                   // 17 - 0 >= 10, but not seen throughout
  EXPECT_EQ(feed(interlocks, 18, 18, 0.01, 0.0), -1);  // 18 - 8 = 10
  EXPECT_EQ(interlocks.armed_at_tick(), 18);
}

TEST(Interlocks, TheArmTimeOutNamesTheTermThatFailedAndItsValue) {
  const RigSpec rig = rig_with(kArmWhen);
  Interlocks interlocks(rig, kPeriod);
  interlocks.set_arm_timeout(0.25);
  EXPECT_EQ(feed(interlocks, 0, 300, -1.25, 0.1), 250);
  EXPECT_FALSE(interlocks.armed());
  EXPECT_EQ(std::string(interlocks.message()),
            "not armed within the arm time-out of 0.25 s: at tick 250 (0.25 s) arm_when 'abs(theta1) < 0.05 and abs(rate) < 0.2' "
            "does not hold; its term 'abs(theta1) < 0.05' fails: abs(theta1) = 1.25, not < 0.05");
  // The term with the most negative margin: here the rate (margin 0.2 - 3 = -2.8 against -0.01).
  Interlocks rate(rig, kPeriod);
  rate.set_arm_timeout(0.01);
  EXPECT_EQ(feed(rate, 0, 20, 0.06, -3.0), 10);
  EXPECT_NE(std::string(rate.message()).find("its term 'abs(rate) < 0.2' fails: abs(rate) = 3, not < 0.2"),
            std::string::npos)
      << rate.message();
  EXPECT_EQ(rate.unmet_condition(),
            "arm_when 'abs(theta1) < 0.05 and abs(rate) < 0.2' does not hold: its term 'abs(rate) < 0.2' fails: "
            "abs(rate) = 3, not < 0.2");
}

// Limits are the armed rig's: a pendulum lying outside them before arming is arm_when's matter.
TEST(Interlocks, LimitsStopOnlyOnceArmedNamingChannelPortValueLimitAndTick) {
  const RigSpec rig = rig_with(kArmWhen);
  Interlocks interlocks(rig, kPeriod);
  EXPECT_EQ(feed(interlocks, 0, 49, 0.9, 0.0), -1);  // beyond 0.5, not armed: no stop
  EXPECT_EQ(feed(interlocks, 50, 60, 0.0, 0.0), -1);
  ASSERT_TRUE(interlocks.armed());
  EXPECT_EQ(feed(interlocks, 61, 70, 0.49, 1.0), -1);  // outside arm_when, inside the limits
  EXPECT_EQ(feed(interlocks, 71, 80, -0.5000001, 0.0), 71);
  EXPECT_EQ(std::string(interlocks.message()),
            "sensor limit: channel 0 (plant.x[0], theta1) reads -0.5000001 at tick 71 (0.071 s), below its limit -0.5 "
            "(limits [-0.5, 0.5])");
}

TEST(Interlocks, DisarmWhenLostStopsWhenTheConditionFails) {
  const RigSpec lost = rig_with("{condition: \"abs(theta1) < 0.05\", dwell: 0 s, disarm_when_lost: true}");
  Interlocks interlocks(lost, kPeriod);
  EXPECT_EQ(feed(interlocks, 0, 0, 0.0, 0.0), -1);
  EXPECT_TRUE(interlocks.armed());  // dwell 0: on the first tick it holds
  EXPECT_EQ(feed(interlocks, 1, 30, 0.049, 0.0), -1);
  EXPECT_EQ(feed(interlocks, 31, 40, 0.05, 0.0), 31);  // `<`: 0.05 itself fails
  EXPECT_EQ(std::string(interlocks.message()),
            "arm_when 'abs(theta1) < 0.05' no longer holds at tick 31 (0.031 s), disarmed (disarm_when_lost): "
            "its term 'abs(theta1) < 0.05' fails: abs(theta1) = 0.05, not < 0.05");
  const RigSpec kept = rig_with("{condition: \"abs(theta1) < 0.05\", dwell: 0 s}");
  Interlocks without(kept, kPeriod);
  EXPECT_EQ(feed(without, 0, 40, 0.0, 0.0), -1);
  EXPECT_EQ(feed(without, 41, 80, 0.3, 0.0), -1);
  EXPECT_TRUE(without.armed());
}

TEST(Interlocks, SaturationIsCountedPerActuatorAndALongRunStops) {
  const RigSpec rig = rig_with("", "max_saturated: 20 ms\n");
  Interlocks interlocks(rig, kPeriod);
  double asked[2] = {3, 0.5}, sent[2] = {3, 0.5};
  std::int64_t tick = 0;
  for (; tick < 50; ++tick) ASSERT_TRUE(interlocks.account_commands(tick, asked, sent));
  // Actuator 0 clipped for 20 ticks (50 .. 69): as long as max_saturated, not longer.
  asked[0] = 30, sent[0] = 12;
  for (; tick < 70; ++tick) ASSERT_TRUE(interlocks.account_commands(tick, asked, sent)) << tick;
  asked[0] = sent[0] = 1;
  asked[1] = NAN, sent[1] = 0;  // a NaN command becomes the safe value: clipped too
  for (; tick < 80; ++tick) ASSERT_TRUE(interlocks.account_commands(tick, asked, sent));
  asked[1] = sent[1] = 0;
  for (; tick < 100; ++tick) ASSERT_TRUE(interlocks.account_commands(tick, asked, sent));
  EXPECT_EQ(interlocks.saturation()[0].clipped_ticks, 20);
  EXPECT_EQ(interlocks.saturation()[0].longest_run, 20);
  EXPECT_EQ(interlocks.saturation()[1].clipped_ticks, 10);
  EXPECT_EQ(interlocks.saturation()[1].longest_run, 10);
  EXPECT_EQ(interlocks.saturation_report(),
            "saturation: plant.V[0] clipped in 20 of 100 armed ticks (20 %), longest run 20 ticks (20 ms)\n"
            "saturation: plant.W[0] clipped in 10 of 100 armed ticks (10 %), longest run 10 ticks (10 ms)\n");
  // A run of 21 ticks stops on its 21st; skipped periods (a gap in the ticks) count as time.
  asked[1] = -4, sent[1] = -1;
  for (std::int64_t first = tick; tick < first + 20; tick += 4) ASSERT_TRUE(interlocks.account_commands(tick, asked, sent));
  EXPECT_FALSE(interlocks.account_commands(120, asked, sent));
  EXPECT_EQ(std::string(interlocks.message()),
            "saturated: the envelope clipped plant.W[0] (channel 1) for 21 ticks in a row (0.021 s) up to tick 120, "
            "longer than max_saturated 0.02 s");
}

}  // namespace interlocks_test
}  // namespace rigflow::hwio
