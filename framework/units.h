// Physical units in parameter values: "-20 deg", "100 deg/s", "5 ms", "2.986 N*m/A".
// Every quantity is converted to SI when read; the unit itself is not kept.
#pragma once

#include <optional>
#include <string>

namespace rigflow {

// The SI factor of a unit expression such as "deg/s", "N*m", "m/s^2", "rpm"; nullopt if any
// factor is unknown. Dimensions are not checked: "deg" and "s" both just scale.
std::optional<double> unit_scale(const std::string& unit);

}  // namespace rigflow
