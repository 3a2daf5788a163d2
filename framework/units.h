// Physical units in parameter values: "-20 deg", "100 deg/s", "5 ms", "2.986 N*m/A".
// Every quantity is converted to SI when read; its dimension is kept so that a value of the
// wrong kind ("t_end: 5 deg") can be refused. docs/yaml.md explains the rules for radians.
#pragma once

#include <optional>
#include <string>

namespace rigflow {

// The exponents of the SI base units a quantity is measured in. The radian is dimensionless in
// SI, but it is tracked here as a base of its own so that an angle given for a time is caught.
struct Dimension {
  int length = 0;   // m
  int mass = 0;     // kg
  int time = 0;     // s
  int current = 0;  // A
  int angle = 0;    // rad

  friend bool operator==(const Dimension&, const Dimension&) = default;
  Dimension operator*(const Dimension& other) const;
  Dimension operator/(const Dimension& other) const;
  // Every exponent times `power`; nullopt when one would not be a whole number (sqrt of a time).
  std::optional<Dimension> raised_to(double power) const;
  bool is_dimensionless() const { return *this == Dimension{}; }
  // The same dimension with the angle exponent left out.
  Dimension without_angle() const;
};

// The dimensions parameters are documented in (registry.h) and messages name.
namespace dimension {
inline constexpr Dimension kNone{};
inline constexpr Dimension kTime{0, 0, 1, 0, 0};
inline constexpr Dimension kFrequency{0, 0, -1, 0, 0};
inline constexpr Dimension kAngle{0, 0, 0, 0, 1};
inline constexpr Dimension kAngularRate{0, 0, -1, 0, 1};
inline constexpr Dimension kLength{1, 0, 0, 0, 0};
inline constexpr Dimension kMass{0, 1, 0, 0, 0};
inline constexpr Dimension kVoltage{2, 1, -3, -1, 0};
inline constexpr Dimension kCurrent{0, 0, 0, 1, 0};
inline constexpr Dimension kSpeed{1, 0, -1, 0, 0};
inline constexpr Dimension kAcceleration{1, 0, -2, 0, 0};
inline constexpr Dimension kForce{1, 1, -2, 0, 0};
inline constexpr Dimension kPressure{-1, 1, -2, 0, 0};
inline constexpr Dimension kEnergy{2, 1, -2, 0, 0};  // also a torque, N*m
inline constexpr Dimension kPower{2, 1, -3, 0, 0};
inline constexpr Dimension kInertia{2, 1, 0, 0, 0};
inline constexpr Dimension kCharge{0, 0, 1, 1, 0};
inline constexpr Dimension kCapacitance{-2, -1, 4, 2, 0};
inline constexpr Dimension kResistance{2, 1, -3, -2, 0};
inline constexpr Dimension kConductance{-2, -1, 3, 2, 0};
inline constexpr Dimension kMagneticFlux{2, 1, -2, -1, 0};  // also a motor's N*m/A and V*s/rad: left unnamed
inline constexpr Dimension kFluxDensity{0, 1, -2, -1, 0};
inline constexpr Dimension kInductance{2, 1, -2, -2, 0};
}  // namespace dimension

// "a time", "an angular rate", "dimensionless", or "a quantity in kg*m^2/s" for one without a name.
std::string dimension_name(const Dimension& dimension);
// The SI unit of a dimension: "kg*m^2/s^2", "rad/s", "1" when dimensionless.
std::string si_unit(const Dimension& dimension);

// Whether a value measured in `given` may be used where `expected` is documented. The non-angle
// exponents must agree. The radian may be left out (SI makes it dimensionless: a damping in
// N*m*s is one in N*m*s/rad), but never added: an angle is not a time. One exception: a frequency
// is not an angular rate, since Hz counts cycles, not radians, and 2*pi would be lost unseen.
bool dimension_accepts(const Dimension& expected, const Dimension& given);

struct Unit {
  double scale = 1.0;  // SI value of one of it
  Dimension dimension;
};

// A unit expression such as "deg/s", "N*m", "m/s^2", "rpm", "1/s", "kg m²", "N·m": factors from
// the table (unit_table.h) joined by '*', '·' or a space (a product) and '/', each with an
// optional integer power "^2", "^-1" or superscript "²", "⁻¹"; "1/" may start it. nullopt if
// any factor is unknown.
std::optional<Unit> parse_unit(const std::string& text);

// The SI factor of a unit expression (parse_unit's scale).
std::optional<double> unit_scale(const std::string& unit);

}  // namespace rigflow
