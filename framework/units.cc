#include "framework/units.h"

#include "framework/unit_table.h"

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
      {kPressure, "a pressure"},
      {kCharge, "a charge"},
      {kCapacitance, "a capacitance"},
      {kConductance, "a conductance"},
      {kFluxDensity, "a magnetic flux density"},
      {kInductance, "an inductance"},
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
  auto it = unit_symbols().find(name);
  if (it == unit_symbols().end()) return std::nullopt;
  const std::optional<Dimension> dimension = it->second.dimension.raised_to(power);
  if (!dimension) return std::nullopt;
  return Unit{std::pow(it->second.scale, power), *dimension};
}

// The UTF-8 superscripts an exponent may be written in: "²" is "2", "⁻" is "-".
const std::vector<std::pair<std::string, char>>& unit_superscripts() {
  static const std::vector<std::pair<std::string, char>> table = {
      {"\u2070", '0'}, {"\u00B9", '1'}, {"\u00B2", '2'}, {"\u00B3", '3'}, {"\u2074", '4'}, {"\u2075", '5'},
      {"\u2076", '6'}, {"\u2077", '7'}, {"\u2078", '8'}, {"\u2079", '9'}, {"\u207B", '-'}};
  return table;
}

// A unit as typed ("kg m²", "N·m", "m / s^2") rewritten with the ASCII operators factor_unit
// reads ("kg*m^2", "N*m", "m/s^2"): a space between two factors is a product, spaces around an
// operator are dropped, a run of superscripts is a power.
std::string ascii_operators(const std::string& written) {
  std::string text;
  bool in_superscript = false;
  for (size_t i = 0; i < written.size();) {
    bool matched = false;
    for (const auto& [glyph, ascii] : unit_superscripts()) {
      if (written.compare(i, glyph.size(), glyph) != 0) continue;
      if (!in_superscript) text += '^';
      text += ascii;
      in_superscript = matched = true;
      i += glyph.size();
      break;
    }
    if (matched) continue;
    in_superscript = false;
    for (const std::string dot : {"\u00B7", "\u22C5"}) {  // the middle dot and the dot operator
      if (written.compare(i, dot.size(), dot) != 0) continue;
      text += '*';
      i += dot.size();
      matched = true;
      break;
    }
    if (!matched) text += written[i++];
  }
  std::string joined;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != ' ' && text[i] != '\t') {
      joined += text[i];
      continue;
    }
    size_t next = text.find_first_not_of(" \t", i);
    if (next == std::string::npos) break;
    const bool around_operator = joined.empty() || std::string("*/^").find(joined.back()) != std::string::npos ||
                                 std::string("*/^").find(text[next]) != std::string::npos;
    if (!around_operator) joined += '*';
    i = next - 1;
  }
  return joined;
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

std::optional<Unit> parse_unit(const std::string& written) {
  std::string text = ascii_operators(written);
  if (text.empty()) return std::nullopt;
  Unit unit;
  bool dividing = false;
  size_t start = 0;
  if (text.rfind("1/", 0) == 0) start = 2, dividing = true;  // "1/s": a reciprocal, nothing before it
  for (size_t i = start; i <= text.size(); ++i) {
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
