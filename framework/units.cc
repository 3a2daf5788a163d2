#include "framework/units.h"

#include <cmath>
#include <map>
#include <vector>

namespace rigflow {

Dimension Dimension::operator*(const Dimension& o) const {
  return {length + o.length, mass + o.mass, time + o.time, current + o.current, angle + o.angle};
}

Dimension Dimension::operator/(const Dimension& o) const {
  return {length - o.length, mass - o.mass, time - o.time, current - o.current, angle - o.angle};
}

std::optional<Dimension> Dimension::raised_to(double power) const {
  bool whole = true;
  const auto scaled = [&](int exponent) {
    const double value = exponent * power;
    if (std::abs(value - std::round(value)) > 1e-9 || std::abs(value) > 1000) whole = false;
    return whole ? static_cast<int>(std::round(value)) : 0;
  };
  Dimension result{scaled(length), scaled(mass), scaled(time), scaled(current), scaled(angle)};
  if (!whole) return std::nullopt;
  return result;
}

Dimension Dimension::without_angle() const {
  Dimension result = *this;
  result.angle = 0;
  return result;
}

namespace {

using namespace dimension;

constexpr Dimension kSpeed{1, 0, -1, 0, 0};
constexpr Dimension kAcceleration{1, 0, -2, 0, 0};
constexpr Dimension kForce{1, 1, -2, 0, 0};
constexpr Dimension kEnergy{2, 1, -2, 0, 0};  // also a torque, N*m
constexpr Dimension kPower{2, 1, -3, 0, 0};
constexpr Dimension kCurrent{0, 0, 0, 1, 0};
constexpr Dimension kResistance{2, 1, -3, -2, 0};
constexpr Dimension kInertia{2, 1, 0, 0, 0};

const std::map<std::string, Unit>& unit_table() {
  static const std::map<std::string, Unit> table = {
      // angle
      {"rad", {1.0, kAngle}}, {"deg", {M_PI / 180.0, kAngle}}, {"rev", {2.0 * M_PI, kAngle}},
      {"mrad", {1e-3, kAngle}},
      // time
      {"s", {1.0, kTime}}, {"ms", {1e-3, kTime}}, {"us", {1e-6, kTime}}, {"ns", {1e-9, kTime}},
      {"min", {60.0, kTime}}, {"h", {3600.0, kTime}},
      // frequency (cycles per second) and speed of rotation (an angle per time)
      {"Hz", {1.0, kFrequency}}, {"kHz", {1e3, kFrequency}}, {"rpm", {2.0 * M_PI / 60.0, kAngularRate}},
      // length
      {"m", {1.0, kLength}}, {"cm", {1e-2, kLength}}, {"mm", {1e-3, kLength}}, {"km", {1e3, kLength}},
      // mass
      {"kg", {1.0, kMass}}, {"g", {1e-3, kMass}},
      // force, torque, energy, power
      {"N", {1.0, kForce}}, {"mN", {1e-3, kForce}}, {"J", {1.0, kEnergy}}, {"W", {1.0, kPower}},
      {"kW", {1e3, kPower}},
      // electrical
      {"V", {1.0, kVoltage}}, {"mV", {1e-3, kVoltage}}, {"A", {1.0, kCurrent}}, {"mA", {1e-3, kCurrent}},
      {"ohm", {1.0, kResistance}}, {"Ohm", {1.0, kResistance}},
      // dimensionless
      {"percent", {0.01, kNone}}, {"%", {0.01, kNone}},
  };
  return table;
}

// Names for the dimensions a reader recognises; the first match names a dimension.
const std::vector<std::pair<Dimension, const char*>>& dimension_names() {
  static const std::vector<std::pair<Dimension, const char*>> names = {
      {kNone, "dimensionless"},
      {kTime, "a time"},
      {kFrequency, "a frequency"},
      {kAngle, "an angle"},
      {kAngularRate, "an angular rate"},
      {Dimension{0, 0, -2, 0, 1}, "an angular acceleration"},
      {kLength, "a length"},
      {kSpeed, "a speed"},
      {kAcceleration, "an acceleration"},
      {kMass, "a mass"},
      {kInertia, "an inertia"},
      {kForce, "a force"},
      {kEnergy, "a torque or an energy"},
      {kPower, "a power"},
      {kVoltage, "a voltage"},
      {kCurrent, "a current"},
      {kResistance, "a resistance"},
  };
  return names;
}

std::optional<Unit> factor_unit(const std::string& factor) {
  std::string name = factor;
  int power = 1;
  if (auto caret = factor.find('^'); caret != std::string::npos) {
    name = factor.substr(0, caret);
    std::string exponent = factor.substr(caret + 1);
    if (exponent.empty()) return std::nullopt;
    size_t used = 0;
    try {
      power = std::stoi(exponent, &used);
    } catch (...) {
      return std::nullopt;
    }
    if (used != exponent.size()) return std::nullopt;
  }
  auto it = unit_table().find(name);
  if (it == unit_table().end()) return std::nullopt;
  const std::optional<Dimension> dimension = it->second.dimension.raised_to(power);
  if (!dimension) return std::nullopt;
  return Unit{std::pow(it->second.scale, power), *dimension};
}

}  // namespace

std::string dimension_name(const Dimension& d) {
  for (const auto& [dimension, name] : dimension_names())
    if (dimension == d) return name;
  // A rate of change of a named quantity (a rate limit): "a voltage per second".
  for (const auto& [dimension, name] : dimension_names())
    if (dimension / kTime == d && dimension != kNone && dimension != kInertia) return std::string(name) + " per second";
  return "a quantity in " + si_unit(d);
}

std::string si_unit(const Dimension& d) {
  const std::pair<const char*, int> bases[] = {
      {"kg", d.mass}, {"m", d.length}, {"s", d.time}, {"A", d.current}, {"rad", d.angle}};
  std::vector<std::string> above, below;
  for (const auto& [symbol, exponent] : bases) {
    if (exponent == 0) continue;
    const int magnitude = std::abs(exponent);
    const std::string factor = magnitude == 1 ? symbol : std::string(symbol) + "^" + std::to_string(magnitude);
    (exponent > 0 ? above : below).push_back(factor);
  }
  const auto join = [](const std::vector<std::string>& factors) {
    std::string text;
    for (const auto& f : factors) text += (text.empty() ? "" : "*") + f;
    return text;
  };
  std::string text = above.empty() ? "1" : join(above);
  if (below.size() == 1) text += "/" + below[0];
  if (below.size() > 1) text += "/(" + join(below) + ")";
  return text;
}

bool dimension_accepts(const Dimension& expected, const Dimension& given) {
  if (given == expected) return true;
  if (given.angle != 0 || given.without_angle() != expected.without_angle()) return false;
  return !(expected == kAngularRate && given == kFrequency);
}

std::optional<Unit> parse_unit(const std::string& text) {
  if (text.empty()) return std::nullopt;
  Unit unit;
  bool dividing = false;
  size_t start = 0;
  for (size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && text[i] != '*' && text[i] != '/') continue;
    auto factor = factor_unit(text.substr(start, i - start));
    if (!factor) return std::nullopt;
    // The same order of operations as before dimensions were kept, so scales stay bit for bit.
    unit.scale = dividing ? unit.scale / factor->scale : unit.scale * factor->scale;
    unit.dimension = dividing ? unit.dimension / factor->dimension : unit.dimension * factor->dimension;
    if (i < text.size()) dividing = text[i] == '/';
    start = i + 1;
  }
  return unit;
}

std::optional<double> unit_scale(const std::string& unit) {
  const std::optional<Unit> parsed = parse_unit(unit);
  if (!parsed) return std::nullopt;
  return parsed->scale;
}

}  // namespace rigflow
