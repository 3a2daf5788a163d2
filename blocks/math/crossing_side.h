// The side of zero a signal z is on, kept as a mode, for blocks whose output jumps where z
// crosses zero (sign, relational, switch): -1 (z < 0), 0 (z exactly 0), +1 (z > 0). The output
// follows the mode, frozen while integrating, so the right-hand side is smooth between events;
// update_modes sets it from z at the start, after events and at sample hits.
//
// The zero-crossing function handed to the solver is z itself, except that it is never exactly
// zero: on the +1 side a z of exactly 0 counts as +1, on the -1 side as -1, and on the 0 side the
// function is -1 while z is exactly 0 and +1 as soon as it is not. So whenever z is strictly on
// another side than the mode, the function has changed sign, and the solver stops exactly there,
// with z strictly on its new side. (CVODE does not report a function that is exactly zero where an
// integration starts: without this, a sign block fed sin(t) from t = 0 would stay at 0.)
#pragma once

#include <cmath>

namespace rigflow {

// update_modes: the side of `z` (NaN keeps the current side; the simulator reports the NaN).
inline int side_of(double z, int current) {
  if (std::isnan(z)) return current;
  return z > 0.0 ? 1 : z < 0.0 ? -1 : 0;
}

// calc_zero_crossings: the function that changes sign where z leaves `side`.
inline double side_crossing(double z, int side) {
  if (side == 0) return z == 0.0 ? -1.0 : 1.0;
  return z != 0.0 ? z : static_cast<double>(side);
}

}  // namespace rigflow
