// framework/values.*: numbers with units, with and without a space before the unit, their
// dimensions through named parameters, and the placed error for a value of the wrong dimension.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/values.h"

namespace rigflow {
namespace {

using namespace dimension;

const SourceLocation kHere{"test.yaml", 4, 9};

Quantity quantity(const std::string& text, const Scope& scope = {}) { return evaluate_quantity(text, scope, kHere); }

std::string error_of(const std::string& text, const Expected& expected, const Scope& scope = {}) {
  try {
    check_dimension(quantity(text, scope), expected, text, kHere);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(Values, AUnitMayFollowANumberWithoutASpace) {
  EXPECT_EQ(quantity("-20deg").value, quantity("-20 deg").value);
  EXPECT_EQ(quantity("-20deg").value, -20 * M_PI / 180.0);
  EXPECT_EQ(quantity("100deg/s").value, quantity("100 deg/s").value);
  EXPECT_EQ(quantity("1e-3s").value, 1e-3);
  EXPECT_EQ(quantity("1e3s").value, 1e3);
  EXPECT_EQ(quantity("2.5ms").value, 2.5e-3);
  EXPECT_EQ(quantity("(1+2)m").value, 3.0);
  EXPECT_EQ(quantity("10%").value, 0.1);
  EXPECT_EQ(quantity("1e-3s").dimension.dimension, kTime);
  EXPECT_EQ(quantity("100deg/s").dimension.dimension, kAngularRate);
  EXPECT_TRUE(quantity("-20deg").dimension.known);
}

TEST(Values, BareNumbersCarryNoUnit) {
  EXPECT_FALSE(quantity("0.5").dimension.known);
  EXPECT_FALSE(quantity("2*pi").dimension.known);
  EXPECT_FALSE(quantity("1e-3").dimension.known);
}

TEST(Values, ANameEndingInDigitsIsNotANumberWithAUnit) {
  Scope scope;
  scope.set_scalar("x1", 2.0);
  scope.set_scalar("g", 9.81);
  EXPECT_EQ(quantity("3*x1", scope).value, 6.0);
  EXPECT_EQ(quantity("2 * g", scope).value, 2 * 9.81);  // 'g' after an operator is the name, not grams
  EXPECT_EQ(quantity("2 g", scope).value, 2e-3);
}

TEST(Values, UnknownUnitsAreNamed) {
  const auto message = [](const std::string& text) {
    try {
      quantity(text);
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("5 fortnights").find("'fortnights' is not a known unit"), std::string::npos);
  EXPECT_NE(message("5fortnights").find("'fortnights' is not a known unit"), std::string::npos);
}

TEST(Values, ParametersCarryTheirDimensionIntoExpressions) {
  Scope scope;
  scope.set_scalar("tau", 0.5, {kTime, true});
  scope.set_scalar("f", 2.0, {kFrequency, true});
  EXPECT_EQ(quantity("1/tau", scope).dimension.dimension, kFrequency);
  EXPECT_EQ(quantity("1/tau", scope).value, 2.0);
  EXPECT_EQ(quantity("2*pi*f", scope).dimension.dimension, kFrequency);
  EXPECT_EQ(quantity("2*pi*f rad", scope).dimension.dimension, kAngularRate);  // the unit multiplies
  scope.set_scalar("tau", 0.5);  // a bare value replaces it
  EXPECT_FALSE(quantity("1/tau", scope).dimension.known);
}

TEST(Values, AWrongDimensionIsAPlacedErrorNamingBoth) {
  EXPECT_EQ(error_of("5 deg", {"t_end", kTime, ""}), "test.yaml:4:9: error: 't_end' is a time, but '5 deg' is an angle");
  EXPECT_EQ(error_of("2 V", {"time", kTime, "block 'u': "}),
            "test.yaml:4:9: error: block 'u': 'time' is a time, but '2 V' is a voltage");
  EXPECT_EQ(error_of("1 Hz", {"range", kAngularRate, ""}),
            "test.yaml:4:9: error: 'range' is an angular rate, but '1 Hz' is a frequency");
  EXPECT_EQ(error_of("2 kg", {"k", kNone, ""}), "test.yaml:4:9: error: 'k' is dimensionless, but '2 kg' is a mass");
  Scope scope;
  scope.set_scalar("T", 0.1, {kAngle, true});
  EXPECT_EQ(error_of("2*T", {"t_end", kTime, ""}, scope),
            "test.yaml:4:9: error: 't_end' is a time, but '2*T' is an angle");
}

TEST(Values, RightDimensionsAndBareNumbersPass) {
  EXPECT_EQ(error_of("5 s", {"t_end", kTime, ""}), "");
  EXPECT_EQ(error_of("5", {"t_end", kTime, ""}), "");
  EXPECT_EQ(error_of("300 ms", {"t_end", kTime, ""}), "");
  EXPECT_EQ(error_of("0.1", {"phase", kAngle, ""}), "");
  EXPECT_EQ(error_of("5 deg", {"phase", kAngle, ""}), "");
  EXPECT_EQ(error_of("60 rpm", {"speed", kAngularRate, ""}), "");
  EXPECT_EQ(error_of("5 deg", {"anything", std::nullopt, ""}), "");
}

TEST(Values, ListsAreCheckedElementByElement) {
  const YAML::Node list = YAML::Load("[1 deg, 2 s]");
  try {
    read_vector(list, Scope{}, "list.yaml", {"x0", kAngle, ""});
    FAIL() << "expected an error";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), "list.yaml:1:9: error: 'x0' is an angle, but '2 s' is a time");
  }
  EXPECT_EQ(read_vector(list, Scope{}, "list.yaml").size(), 2);  // unchecked without a dimension
}

}  // namespace
}  // namespace rigflow
