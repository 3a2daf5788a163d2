// framework/unit_table.*: the units an engineer types parse to the SI scale and dimension of
// their definitions. References: the SI brochure (BIPM, 9th edition 2019, tables 2, 4, 7 and 8),
// 1 rpm = 2π/60 rad/s, and the standard acceleration of gravity g_n = 9.80665 m/s² (3rd CGPM,
// 1901). Dimensions are written out as exponents of {m, kg, s, A, rad} here, not read back from
// the table.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "framework/unit_table.h"
#include "framework/values.h"

namespace rigflow {
namespace unit_table_test {

constexpr Dimension kMetre{1, 0, 0, 0, 0}, kKilogram{0, 1, 0, 0, 0}, kSecond{0, 0, 1, 0, 0}, kAmpere{0, 0, 0, 1, 0},
    kRadian{0, 0, 0, 0, 1};

Dimension power(const Dimension& base, int exponent) { return *base.raised_to(exponent); }

// The unit's scale and dimension, or a failure naming it.
void expect_unit(const std::string& text, double scale, const Dimension& dimension) {
  const std::optional<Unit> unit = parse_unit(text);
  ASSERT_TRUE(unit) << "'" << text << "' is refused";
  EXPECT_NEAR(unit->scale, scale, 1e-15 * std::abs(scale)) << text;
  EXPECT_EQ(unit->dimension, dimension) << text;
}

TEST(UnitTable, ElectricalUnitsFollowTheSiDefinitions) {
  const Dimension volt = power(kMetre, 2) * kKilogram / power(kSecond, 3) / kAmpere;  // W/A
  const Dimension ohm = volt / kAmpere;
  expect_unit("V", 1, volt);
  expect_unit("A", 1, kAmpere);
  for (const char* spelling : {"ohm", "Ohm", "\u03A9", "\u2126"}) expect_unit(spelling, 1, ohm);
  expect_unit("kohm", 1e3, ohm);
  expect_unit("k\u03A9", 1e3, ohm);
  expect_unit("M\u03A9", 1e6, ohm);
  expect_unit("H", 1, volt * kSecond / kAmpere);  // Wb/A = V*s/A
  expect_unit("mH", 1e-3, volt * kSecond / kAmpere);
  expect_unit("uH", 1e-6, volt * kSecond / kAmpere);
  expect_unit("F", 1, kAmpere * kSecond / volt);  // C/V
  expect_unit("nF", 1e-9, kAmpere * kSecond / volt);
  expect_unit("\u00B5F", 1e-6, kAmpere * kSecond / volt);
  expect_unit("W", 1, volt * kAmpere);
  expect_unit("kW", 1e3, volt * kAmpere);
  expect_unit("C", 1, kAmpere * kSecond);
  expect_unit("S", 1, kAmpere / volt);
  expect_unit("Wb", 1, volt * kSecond);
  expect_unit("T", 1, volt * kSecond / power(kMetre, 2));
  expect_unit("mA", 1e-3, kAmpere);
  expect_unit("mV", 1e-3, volt);
  EXPECT_EQ(dimension_name(parse_unit("H")->dimension), "an inductance");
  EXPECT_EQ(dimension_name(parse_unit("F")->dimension), "a capacitance");
}

TEST(UnitTable, MechanicalUnits) {
  const Dimension newton = kMetre * kKilogram / power(kSecond, 2);
  expect_unit("N", 1, newton);
  expect_unit("N m", 1, newton * kMetre);
  expect_unit("N*m", 1, newton * kMetre);
  expect_unit("N\u00B7m", 1, newton * kMetre);  // N·m
  expect_unit("mN m", 1e-3, newton * kMetre);
  expect_unit("kg m\u00B2", 1, kKilogram * power(kMetre, 2));  // kg m²
  expect_unit("kg*m^2", 1, kKilogram * power(kMetre, 2));
  expect_unit("g cm\u00B2", 1e-3 * 1e-4, kKilogram * power(kMetre, 2));
  expect_unit("rpm", 2 * M_PI / 60, kRadian / kSecond);
  expect_unit("deg", M_PI / 180, kRadian);
  expect_unit("\u00B0", M_PI / 180, kRadian);  // °
  expect_unit("deg/s", M_PI / 180, kRadian / kSecond);
  expect_unit("rad/s", 1, kRadian / kSecond);
  expect_unit("g_n", 9.80665, kMetre / power(kSecond, 2));
  expect_unit("g0", 9.80665, kMetre / power(kSecond, 2));
  expect_unit("g", 1e-3, kKilogram);  // the gram: SI's g, never gravity
  expect_unit("mg", 1e-6, kKilogram);
  expect_unit("kPa", 1e3, newton / power(kMetre, 2));
  expect_unit("m/s\u00B2", 1, kMetre / power(kSecond, 2));
  expect_unit("m s\u207B\u00B2", 1, kMetre / power(kSecond, 2));  // m s⁻²
  expect_unit("m / s^2", 1, kMetre / power(kSecond, 2));
}

TEST(UnitTable, TimeAndFrequency) {
  expect_unit("ms", 1e-3, kSecond);
  for (const char* spelling : {"us", "\u00B5s", "\u03BCs"}) expect_unit(spelling, 1e-6, kSecond);  // µ and μ
  expect_unit("ns", 1e-9, kSecond);
  expect_unit("min", 60, kSecond);
  expect_unit("h", 3600, kSecond);
  expect_unit("Hz", 1, power(kSecond, -1));
  expect_unit("kHz", 1e3, power(kSecond, -1));
  expect_unit("MHz", 1e6, power(kSecond, -1));
  expect_unit("1/s", 1, power(kSecond, -1));
  expect_unit("1/ms", 1e3, power(kSecond, -1));
  expect_unit("s^-1", 1, power(kSecond, -1));
  EXPECT_FALSE(dimension_accepts(dimension::kAngularRate, parse_unit("1/s")->dimension));  // no radian added
}

TEST(UnitTable, EveryPrefixOfTheSiBrochure) {
  // SI brochure table 7, typed here.
  const std::vector<std::pair<std::string, int>> prefixes = {
      {"q", -30}, {"r", -27}, {"y", -24}, {"z", -21}, {"a", -18}, {"f", -15}, {"p", -12}, {"n", -9},
      {"u", -6},  {"m", -3},  {"c", -2},  {"d", -1},  {"da", 1},  {"h", 2},   {"k", 3},   {"M", 6},
      {"G", 9},   {"T", 12},  {"P", 15},  {"E", 18},  {"Z", 21},  {"Y", 24},  {"R", 27},  {"Q", 30}};
  for (const auto& [prefix, exponent] : prefixes) {
    expect_unit(prefix + "m", std::pow(10.0, exponent), kMetre);
    expect_unit(prefix + "V", std::pow(10.0, exponent), parse_unit("W/A")->dimension);
    if (exponent != 3) expect_unit(prefix + "g", std::pow(10.0, exponent - 3), kKilogram);
  }
  EXPECT_EQ(unit_prefixes().size(), prefixes.size());
}

TEST(UnitTable, ScalesStayExactDecimals) {
  // A value in ms must be the same double as its number times 1e-3, as it was before the table
  // was generated.
  EXPECT_EQ(*unit_scale("ms"), 1e-3);
  EXPECT_EQ(*unit_scale("us"), 1e-6);
  EXPECT_EQ(*unit_scale("mg"), 1e-6);
  EXPECT_EQ(*unit_scale("kHz"), 1e3);
  EXPECT_EQ(*unit_scale("mm"), 1e-3);
}

TEST(UnitTable, MalformedUnitsAreRefused) {
  for (const char* text : {"kkg", "mkg", "km^", "1", "2/s", "1/", "1*s", "*m", "m*", "N  *", "mmin", "krpm", "kdeg",
                           "dam^x", "\u00B2"})
    EXPECT_FALSE(parse_unit(text)) << text;
}

// The spellings reach the values of a diagram: a number followed by the unit, with or without a space.
TEST(UnitTable, ValuesTakeTheUnitsAsTyped) {
  const SourceLocation here{"test.yaml", 3, 5};
  const auto value = [&](const std::string& text) { return evaluate_quantity(text, Scope{}, here); };
  EXPECT_DOUBLE_EQ(value("10 mH").value, 10e-3);
  EXPECT_DOUBLE_EQ(value("0.01 kg m\u00B2").value, 0.01);
  EXPECT_EQ(value("0.01 kg m\u00B2").dimension.dimension, dimension::kInertia);
  EXPECT_DOUBLE_EQ(value("2 N m").value, 2.0);
  EXPECT_EQ(value("2 N m").dimension.dimension, dimension::kEnergy);
  EXPECT_DOUBLE_EQ(value("3000 rpm").value, 100 * M_PI);
  EXPECT_DOUBLE_EQ(value("20 \u00B5s").value, 20e-6);
  EXPECT_DOUBLE_EQ(value("20\u00B5s").value, 20e-6);
  EXPECT_DOUBLE_EQ(value("4.7k\u03A9").value, 4.7e3);
  EXPECT_DOUBLE_EQ(value("90\u00B0").value, M_PI / 2);
  EXPECT_DOUBLE_EQ(value("50 1/s").value, 50);
  EXPECT_DOUBLE_EQ(value("2 g_n").value, 2 * 9.80665);
  EXPECT_DOUBLE_EQ(value("9.8 m / s^2").value, 9.8);
  EXPECT_DOUBLE_EQ(value("2 * pi rad").value, 2 * M_PI);
}

TEST(UnitTable, AGramWhereAnAccelerationIsExpectedPointsToGn) {
  const SourceLocation here{"test.yaml", 3, 5};
  const Quantity q = evaluate_quantity("3 g", Scope{}, here);
  try {
    check_dimension(q, Expected{"a", dimension::kAcceleration, ""}, "3 g", here);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("the standard gravity is g_n"), std::string::npos) << e.what();
  }
}

}  // namespace unit_table_test
}  // namespace rigflow
