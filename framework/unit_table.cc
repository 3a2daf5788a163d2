#include "framework/unit_table.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace rigflow {

namespace {

using namespace dimension;

UnitEntry unit_entry_of(std::string symbol, std::vector<std::string> aliases, std::string name, std::string definition,
                double scale, Dimension dimension, bool takes_prefixes) {
  return {std::move(symbol), std::move(aliases), std::move(name), std::move(definition), {scale, dimension},
          takes_prefixes};
}

}  // namespace

const std::vector<UnitEntry>& unit_entries() {
  // Definitions from the SI brochure, 9th edition (BIPM 2019), tables 2, 4 and 8; the standard
  // acceleration of gravity g_n from the 3rd CGPM (1901), as the brochure quotes it.
  static const std::vector<UnitEntry> entries = {
      // SI base units (kelvin, mole and candela have no dimension here), and the radian, which
      // rigflow keeps as a base of its own (units.h).
      unit_entry_of("m", {}, "metre", "SI base unit", 1.0, kLength, true),
      unit_entry_of("kg", {}, "kilogram", "SI base unit", 1.0, kMass, false),
      unit_entry_of("g", {}, "gram", "10^-3 kg (takes the prefixes: mg, µg; kg is the base unit)", 1e-3, kMass, true),
      unit_entry_of("s", {}, "second", "SI base unit", 1.0, kTime, true),
      unit_entry_of("A", {}, "ampere", "SI base unit", 1.0, kCurrent, true),
      unit_entry_of("rad", {}, "radian", "m/m (kept as a dimension, see below)", 1.0, kAngle, true),
      // SI derived units with special names
      unit_entry_of("Hz", {}, "hertz", "1/s (cycles per second, not rad/s)", 1.0, kFrequency, true),
      unit_entry_of("N", {}, "newton", "kg*m/s^2", 1.0, kForce, true),
      unit_entry_of("Pa", {}, "pascal", "N/m^2", 1.0, kPressure, true),
      unit_entry_of("J", {}, "joule", "N*m", 1.0, kEnergy, true),
      unit_entry_of("W", {}, "watt", "J/s", 1.0, kPower, true),
      unit_entry_of("C", {}, "coulomb", "A*s", 1.0, kCharge, true),
      unit_entry_of("V", {}, "volt", "W/A", 1.0, kVoltage, true),
      unit_entry_of("F", {}, "farad", "C/V", 1.0, kCapacitance, true),
      unit_entry_of("\u03A9", {"\u2126", "ohm", "Ohm"}, "ohm (Greek \u03A9 U+03A9, or the ohm sign U+2126)", "V/A",
                    1.0, kResistance, true),
      unit_entry_of("S", {}, "siemens", "A/V", 1.0, kConductance, true),
      unit_entry_of("Wb", {}, "weber", "V*s", 1.0, kMagneticFlux, true),
      unit_entry_of("T", {}, "tesla", "Wb/m^2", 1.0, kFluxDensity, true),
      unit_entry_of("H", {}, "henry", "Wb/A", 1.0, kInductance, true),
      // Units accepted for use with the SI, and two every engineer types
      unit_entry_of("min", {}, "minute", "60 s", 60.0, kTime, false),
      unit_entry_of("h", {}, "hour", "3600 s", 3600.0, kTime, false),
      unit_entry_of("deg", {"\u00B0"}, "degree", "π/180 rad", M_PI / 180.0, kAngle, false),
      unit_entry_of("rev", {}, "revolution", "2π rad", 2.0 * M_PI, kAngle, false),
      unit_entry_of("rpm", {}, "revolution per minute", "2π/60 rad/s", 2.0 * M_PI / 60.0, kAngularRate, false),
      unit_entry_of("g_n", {"g0"}, "standard acceleration of gravity", "9.80665 m/s^2 (`g` alone is the gram)", 9.80665,
            kAcceleration, false),
      unit_entry_of("%", {"percent"}, "percent", "0.01", 0.01, kNone, false),
  };
  return entries;
}

const std::vector<UnitPrefix>& unit_prefixes() {
  // SI brochure, table 7: the 24 prefixes (ronna, quetta, ronto and quecto added in 2022).
  static const std::vector<UnitPrefix> prefixes = {
      {{"q"}, "quecto", -30}, {{"r"}, "ronto", -27}, {{"y"}, "yocto", -24}, {{"z"}, "zepto", -21},
      {{"a"}, "atto", -18},   {{"f"}, "femto", -15}, {{"p"}, "pico", -12},  {{"n"}, "nano", -9},
      {{"\u00B5", "\u03BC", "u"}, "micro (the micro sign U+00B5, or Greek \u03BC U+03BC)", -6},
      {{"m"}, "milli", -3},   {{"c"}, "centi", -2},  {{"d"}, "deci", -1},   {{"da"}, "deca", 1},
      {{"h"}, "hecto", 2},    {{"k"}, "kilo", 3},    {{"M"}, "mega", 6},    {{"G"}, "giga", 9},
      {{"T"}, "tera", 12},    {{"P"}, "peta", 15},   {{"E"}, "exa", 18},    {{"Z"}, "zetta", 21},
      {{"Y"}, "yotta", 24},   {{"R"}, "ronna", 27},  {{"Q"}, "quetta", 30},
  };
  return prefixes;
}

const std::map<std::string, Unit>& unit_symbols() {
  static const std::map<std::string, Unit> symbols = [] {
    std::map<std::string, Unit> table;
    const auto add = [&](const std::string& spelling, const Unit& unit) {
      // Two units spelt alike would make one of them unreachable: refuse the table.
      if (!table.emplace(spelling, unit).second)
        throw std::logic_error("unit table: '" + spelling + "' spelt twice");
    };
    for (const UnitEntry& e : unit_entries()) {
      std::vector<std::string> spellings = {e.symbol};
      spellings.insert(spellings.end(), e.aliases.begin(), e.aliases.end());
      for (const std::string& spelling : spellings) add(spelling, e.unit);
      if (!e.takes_prefixes) continue;
      for (const UnitPrefix& prefix : unit_prefixes()) {
        if (e.symbol == "g" && prefix.exponent == 3) continue;  // kg is listed as the base unit
        // The power of ten read as a decimal literal, so that "ms" is exactly 1e-3 and "mg" 1e-6.
        const int exponent = prefix.exponent + (e.symbol == "g" ? -3 : 0);
        const Unit prefixed{std::stod("1e" + std::to_string(exponent)), e.unit.dimension};
        for (const std::string& p : prefix.spellings)
          for (const std::string& spelling : spellings) add(p + spelling, prefixed);
      }
    }
    return table;
  }();
  return symbols;
}

namespace {

std::string unit_code_list(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& w : words) text += (text.empty() ? "" : ", ") + ("`" + w + "`");
  return text;
}

std::string unit_si_value(const Unit& unit) {
  char number[32];
  std::snprintf(number, sizeof number, "%.10g", unit.scale);
  const std::string si = si_unit(unit.dimension);
  return si == "1" ? std::string(number) : std::string(number) + " " + si;
}

}  // namespace

std::string units_markdown() {
  std::ostringstream out;
  out << "<!-- Generated from the unit table (framework/unit_table.cc) by `rigflow blocks --units`; do not edit by "
         "hand. -->\n\n";
  out << "| unit | also written | name | definition | in SI | dimension | SI prefixes |\n"
         "|---|---|---|---|---|---|---|\n";
  for (const UnitEntry& e : unit_entries()) {
    out << "| `" << e.symbol << "` | " << unit_code_list(e.aliases) << " | " << e.name << " | " << e.definition << " | "
        << unit_si_value(e.unit) << " | " << dimension_name(e.unit.dimension) << " | "
        << (e.takes_prefixes ? "yes" : "") << " |\n";
  }
  out << "\nThe SI prefixes go before a unit marked *yes*, with no space: `mH`, `kΩ`, `kohm`, `µs`, `us`, `kHz`, "
         "`MPa`, `mg`.\n\n| prefix | also written | name | factor |\n|---|---|---|---|\n";
  for (const UnitPrefix& p : unit_prefixes()) {
    const std::vector<std::string> others(p.spellings.begin() + 1, p.spellings.end());
    out << "| `" << p.spellings[0] << "` | " << unit_code_list(others) << " | " << p.name << " | 10^" << p.exponent
        << " |\n";
  }
  return out.str();
}

}  // namespace rigflow
