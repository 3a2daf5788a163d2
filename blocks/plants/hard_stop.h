// An inelastic hard stop on one coordinate of a mechanical plant: the coordinate q stays in
// [lower, upper]. Free, q moves as the dynamics say; at an impact (q reaching a stop while moving
// into it) the plant's impulse law takes the rate into the stop to zero; held, q and q' stay
// fixed while the stop's reaction pushes the right way (positive at the lower stop, negative at
// the upper), and the coordinate leaves the stop when the reaction would have to pull.
// Each stop pair has two zero-crossing functions (the plant's calc_zero_crossings):
//   free:            z_lower = q - lower,   z_upper = upper - q   (fall through 0 at an impact)
//   held at lower:   z_lower = reaction                           (falls through 0 at lift-off)
//   held at upper:   z_upper = -reaction
#pragma once

#include <cmath>
#include <limits>

namespace rigflow {

enum class StopContact { kFree = 0, kAtLower = 1, kAtUpper = 2 };

struct HardStop {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();

  bool enabled() const { return std::isfinite(lower) || std::isfinite(upper); }
  // On or past a stop. CVODE locates an impact to within its tolerances and a fixed step
  // notices it at the step's end, so "on" allows a hair inside and anything beyond.
  bool on_lower(double q) const { return q <= lower + tolerance(lower); }
  bool on_upper(double q) const { return q >= upper - tolerance(upper); }
  // The stop that q moving at `rate` runs into, if any.
  StopContact hit(double q, double rate) const {
    if (on_lower(q) && rate < 0.0) return StopContact::kAtLower;
    if (on_upper(q) && rate > 0.0) return StopContact::kAtUpper;
    return StopContact::kFree;
  }
  double position(StopContact contact) const { return contact == StopContact::kAtLower ? lower : upper; }
  // Whether a stop's reaction of this sign holds the coordinate there.
  static bool holds(StopContact contact, double reaction) {
    return contact == StopContact::kAtLower ? reaction > 0.0 : contact == StopContact::kAtUpper && reaction < 0.0;
  }
  // A missing stop's function stays at 1: it never crosses.
  void zero_crossings(StopContact contact, double q, double reaction, double* z) const {
    z[0] = contact == StopContact::kAtLower ? reaction : std::isfinite(lower) ? q - lower : 1.0;
    z[1] = contact == StopContact::kAtUpper ? -reaction : std::isfinite(upper) ? upper - q : 1.0;
  }

 private:
  static double tolerance(double stop) { return 1e-9 * std::max(1.0, std::abs(stop)); }
};

}  // namespace rigflow
