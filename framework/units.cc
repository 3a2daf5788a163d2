#include "framework/units.h"

#include <cmath>
#include <map>

namespace rigflow {

namespace {

const std::map<std::string, double>& unit_table() {
  static const std::map<std::string, double> table = {
      // angle
      {"rad", 1.0}, {"deg", M_PI / 180.0}, {"rev", 2.0 * M_PI}, {"mrad", 1e-3},
      // time
      {"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}, {"min", 60.0}, {"h", 3600.0},
      // frequency and speed of rotation
      {"Hz", 1.0}, {"kHz", 1e3}, {"rpm", 2.0 * M_PI / 60.0},
      // length
      {"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}, {"km", 1e3},
      // mass
      {"kg", 1.0}, {"g", 1e-3},
      // force, torque, energy, power
      {"N", 1.0}, {"mN", 1e-3}, {"J", 1.0}, {"W", 1.0}, {"kW", 1e3},
      // electrical
      {"V", 1.0}, {"mV", 1e-3}, {"A", 1.0}, {"mA", 1e-3}, {"ohm", 1.0}, {"Ohm", 1.0},
      // dimensionless
      {"percent", 0.01}, {"%", 0.01},
  };
  return table;
}

std::optional<double> factor_scale(const std::string& factor) {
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
  return std::pow(it->second, power);
}

}  // namespace

std::optional<double> unit_scale(const std::string& unit) {
  if (unit.empty()) return std::nullopt;
  double scale = 1.0;
  bool dividing = false;
  size_t start = 0;
  for (size_t i = 0; i <= unit.size(); ++i) {
    if (i < unit.size() && unit[i] != '*' && unit[i] != '/') continue;
    auto factor = factor_scale(unit.substr(start, i - start));
    if (!factor) return std::nullopt;
    scale = dividing ? scale / *factor : scale * *factor;
    if (i < unit.size()) dividing = unit[i] == '/';
    start = i + 1;
  }
  return scale;
}

}  // namespace rigflow
