// Pairs of per-element limits (saturation, dead_zone), each given as a scalar or a vector.
// A scalar applies to every element; if both are scalars the width is inherited.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "framework/block.h"

namespace rigflow {

// Checks the two limit vectors and returns the block width they imply (kInheritedWidth when both
// are scalars). Throws std::invalid_argument naming the parameters.
inline int width_of_limits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const std::string& lower_name,
                           const std::string& upper_name) {
  if (lower.size() == 0 || upper.size() == 0)
    throw std::invalid_argument("'" + lower_name + "' and '" + upper_name + "' must not be empty");
  if (lower.size() > 1 && upper.size() > 1 && lower.size() != upper.size())
    throw std::invalid_argument("'" + lower_name + "' has " + std::to_string(lower.size()) + " elements but '" +
                                upper_name + "' has " + std::to_string(upper.size()));
  const Eigen::Index width = std::max(lower.size(), upper.size());
  for (Eigen::Index i = 0; i < width; ++i) {
    const double low = lower[lower.size() > 1 ? i : 0], high = upper[upper.size() > 1 ? i : 0];
    if (!(low <= high))
      throw std::invalid_argument("'" + lower_name + "' must not exceed '" + upper_name + "'" +
                                  (width > 1 ? " (element " + std::to_string(i) + ")" : std::string()) + ": " +
                                  std::to_string(low) + " > " + std::to_string(high));
  }
  return width > 1 ? static_cast<int>(width) : kInheritedWidth;
}

// `limit` repeated to `width` elements if it is a scalar.
inline Eigen::VectorXd broadcast_limit(const Eigen::VectorXd& limit, int width) {
  return limit.size() == 1 ? Eigen::VectorXd::Constant(width, limit[0]) : limit;
}

// Modes of an element against a band [low, high]: inside, below or above (saturation, dead_zone).
// Zero crossings 2i (in - low) and 2i + 1 (in - high) mark the band's edges.
enum BandMode { kInsideBand = 0, kBelowBand = 1, kAboveBand = 2 };

// The mode for input `u`. Exactly on an edge the current mode stands: CVODE may return an event
// with the input exactly on the limit, and then only the crossing's direction (band_mode_after)
// tells which side the input is going to.
inline int band_mode(double u, double low, double high, int current) {
  if (u < low) return kBelowBand;
  if (u > high) return kAboveBand;
  if (u > low && u < high) return kInsideBand;
  return current;
}

// The mode an element enters when its edge crossing `index` (2i: low, 2i + 1: high) fires.
inline int band_mode_after(int index, int direction) {
  if (index % 2 == 0) return direction < 0 ? kBelowBand : kInsideBand;
  return direction > 0 ? kAboveBand : kInsideBand;
}

}  // namespace rigflow
