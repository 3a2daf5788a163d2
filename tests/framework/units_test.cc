// framework/units.*: the unit table's scales and dimensions, the names messages give dimensions,
// and which dimension a parameter accepts (the radian rules of docs/yaml.md).
#include <gtest/gtest.h>

#include <cmath>

#include "framework/units.h"

namespace rigflow {
namespace {

using namespace dimension;

TEST(Units, ScalesAreTheSameAsBeforeDimensionsWereKept) {
  EXPECT_EQ(*unit_scale("deg"), M_PI / 180.0);
  EXPECT_EQ(*unit_scale("deg/s"), M_PI / 180.0 / 1.0);
  EXPECT_EQ(*unit_scale("rpm"), 2.0 * M_PI / 60.0);
  EXPECT_EQ(*unit_scale("ms"), 1e-3);
  EXPECT_EQ(*unit_scale("m/s^2"), 1.0);
  EXPECT_EQ(*unit_scale("mm^2"), std::pow(1e-3, 2));
  EXPECT_EQ(*unit_scale("%"), 0.01);
  EXPECT_FALSE(unit_scale("fortnight"));
  EXPECT_FALSE(unit_scale("m^"));
  EXPECT_FALSE(unit_scale("m^x"));
  EXPECT_FALSE(unit_scale(""));
}

TEST(Units, EveryUnitHasADimension) {
  EXPECT_EQ(parse_unit("s")->dimension, kTime);
  EXPECT_EQ(parse_unit("ms")->dimension, kTime);
  EXPECT_EQ(parse_unit("Hz")->dimension, kFrequency);
  EXPECT_EQ(parse_unit("deg")->dimension, kAngle);
  EXPECT_EQ(parse_unit("deg/s")->dimension, kAngularRate);
  EXPECT_EQ(parse_unit("rpm")->dimension, kAngularRate);
  EXPECT_EQ(parse_unit("V")->dimension, kVoltage);
  EXPECT_EQ(parse_unit("N*m/A")->dimension, parse_unit("V*s")->dimension);  // Kt and Kb agree in SI
  EXPECT_EQ(parse_unit("kg*m^2")->dimension, (Dimension{2, 1, 0, 0, 0}));
  EXPECT_EQ(parse_unit("ohm")->dimension, parse_unit("V/A")->dimension);
  EXPECT_EQ(parse_unit("W")->dimension, parse_unit("V*A")->dimension);
  EXPECT_EQ(parse_unit("J")->dimension, parse_unit("N*m")->dimension);
  EXPECT_TRUE(parse_unit("percent")->dimension.is_dimensionless());
}

TEST(Units, DimensionsAreNamedInMessages) {
  EXPECT_EQ(dimension_name(kTime), "a time");
  EXPECT_EQ(dimension_name(kAngle), "an angle");
  EXPECT_EQ(dimension_name(kAngularRate), "an angular rate");
  EXPECT_EQ(dimension_name(kVoltage), "a voltage");
  EXPECT_EQ(dimension_name(parse_unit("N*m")->dimension), "a torque or an energy");
  EXPECT_EQ(dimension_name(parse_unit("kg*m^2")->dimension), "an inertia");
  EXPECT_EQ(dimension_name(Dimension{}), "dimensionless");
  EXPECT_EQ(dimension_name(parse_unit("V/s")->dimension), "a voltage per second");
  EXPECT_EQ(dimension_name(parse_unit("N*m*s")->dimension), "a quantity in kg*m^2/s");
  EXPECT_EQ(si_unit(parse_unit("N*m*s/rad")->dimension), "kg*m^2/(s*rad)");
  EXPECT_EQ(si_unit(Dimension{}), "1");
}

TEST(Units, PowersMustStayWhole) {
  EXPECT_EQ(*parse_unit("m^2")->dimension.raised_to(0.5), kLength);
  EXPECT_FALSE(kTime.raised_to(0.5));
  EXPECT_EQ(*kFrequency.raised_to(-1), kTime);
}

TEST(Units, AnAngleIsNeverAcceptedWhereNoneIsExpected) {
  EXPECT_FALSE(dimension_accepts(kTime, kAngle));
  EXPECT_FALSE(dimension_accepts(kNone, kAngle));
  EXPECT_FALSE(dimension_accepts(kFrequency, kAngularRate));  // sine's frequency: 10 rad/s
  EXPECT_FALSE(dimension_accepts(kTime, kVoltage));
}

TEST(Units, TheRadianMayBeLeftOut) {
  EXPECT_TRUE(dimension_accepts(kAngle, kNone));  // atan(0.5), a dimensionless ratio
  EXPECT_TRUE(dimension_accepts(parse_unit("N*m*s/rad")->dimension, parse_unit("N*m*s")->dimension));
  EXPECT_TRUE(dimension_accepts(parse_unit("V*s/rad")->dimension, parse_unit("V*s")->dimension));
  EXPECT_TRUE(dimension_accepts(kAngularRate, kAngularRate));
}

TEST(Units, AFrequencyIsNotAnAngularRate) {
  // Hz counts cycles: 1 Hz read as 1 rad/s would lose 2*pi without a word.
  EXPECT_FALSE(dimension_accepts(kAngularRate, kFrequency));
}

}  // namespace
}  // namespace rigflow
