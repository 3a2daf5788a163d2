// framework/expression_dimension.*: what an expression over named quantities measures, and the
// placed errors for expressions that mix dimensions.
#include <gtest/gtest.h>

#include <map>

#include "framework/expression_dimension.h"

namespace rigflow {
namespace {

using namespace dimension;

// Names and their dimensions as a diagram's parameters would give them.
const std::map<std::string, Dimension> kNames = {
    {"tau", kTime}, {"theta", kAngle}, {"f", kFrequency}, {"L", kLength}, {"area", Dimension{2, 0, 0, 0, 0}},
    {"omega", kAngularRate}, {"V0", kVoltage}, {"ratio", kNone}};

ValueDimension of(const std::string& text) {
  return expression_dimension(
      text,
      [](const std::string& name) -> std::optional<Dimension> {
        auto it = kNames.find(name);
        return it == kNames.end() ? std::nullopt : std::optional<Dimension>(it->second);
      },
      [](const std::string& exponent) { return std::stod(exponent.front() == '(' ? exponent.substr(1) : exponent); },
      {"test.yaml", 3, 7});
}

std::string error_of(const std::string& text) {
  try {
    of(text);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(ExpressionDimension, BareNumbersFitAnything) {
  EXPECT_FALSE(of("2*pi/10").known);
  EXPECT_FALSE(of("k*3").known);  // a bare parameter
  EXPECT_FALSE(of("sin(0.3)^2 + max(1, 2)").known);
}

TEST(ExpressionDimension, CarriesDimensionsThroughArithmetic) {
  EXPECT_EQ(of("1/tau").dimension, kFrequency);
  EXPECT_EQ(of("2*pi*f").dimension, kFrequency);
  EXPECT_EQ(of("tau*f").dimension, kNone);
  EXPECT_TRUE(of("tau*f").known);
  EXPECT_EQ(of("L^2").dimension, (Dimension{2, 0, 0, 0, 0}));
  EXPECT_EQ(of("L^-1").dimension, (Dimension{-1, 0, 0, 0, 0}));
  EXPECT_EQ(of("sqrt(area)").dimension, kLength);
  EXPECT_EQ(of("-(tau + 0.1)").dimension, kTime);  // a bare number added takes the other side's
  EXPECT_EQ(of("theta/tau").dimension, kAngularRate);
  EXPECT_EQ(of("abs(V0)").dimension, kVoltage);
  EXPECT_EQ(of("min(tau, 2*tau, 0.5)").dimension, kTime);
  EXPECT_EQ(of("tau > 1 ? tau : 2*tau").dimension, kTime);
}

TEST(ExpressionDimension, AnglesAndTrigonometry) {
  EXPECT_EQ(of("sin(theta)").dimension, kNone);
  EXPECT_EQ(of("atan(ratio)").dimension, kAngle);
  EXPECT_EQ(of("atan2(L, 2*L)").dimension, kAngle);
  EXPECT_EQ(of("theta + atan(ratio)").dimension, kAngle);
  EXPECT_EQ(of("theta + ratio").dimension, kAngle);  // the radian is dimensionless in SI
}

TEST(ExpressionDimension, MixedDimensionsArePlacedErrors) {
  EXPECT_EQ(error_of("tau + theta"),
            "test.yaml:3:7: error: cannot evaluate 'tau + theta': cannot add a time and an angle");
  EXPECT_EQ(error_of("f - omega"),
            "test.yaml:3:7: error: cannot evaluate 'f - omega': cannot subtract a frequency and an angular rate");
  EXPECT_NE(error_of("tau < L").find("cannot compare a time and a length"), std::string::npos);
  EXPECT_NE(error_of("sin(tau)").find("sin takes an angle or a plain number, but 'tau' is a time"), std::string::npos);
  EXPECT_NE(error_of("exp(L)").find("exp takes a plain number, but 'L' is a length"), std::string::npos);
  EXPECT_NE(error_of("sqrt(tau)").find("'tau' is a time"), std::string::npos);
  EXPECT_NE(error_of("tau^0.5").find("'tau' is a time, which has no power 0.5"), std::string::npos);
  EXPECT_NE(error_of("2^tau").find("the exponent 'tau' is a time, not a number"), std::string::npos);
  EXPECT_NE(error_of("max(tau, V0)").find("max takes a time like its other arguments, but 'V0' is a voltage"),
            std::string::npos);
  EXPECT_NE(error_of("tau > 0 ? tau : theta").find("cannot choose between a time and an angle"), std::string::npos);
}

TEST(ExpressionDimension, SyntaxItDoesNotKnowIsRefusedOnlyWithUnits) {
  EXPECT_FALSE(of("3 $ 4").known);
  EXPECT_NE(error_of("tau $ 4").find("cannot work out the dimension of 'tau $ 4'"), std::string::npos);
}

}  // namespace
}  // namespace rigflow
