// Piecewise-constant levels of a signal, kept as a mode: the quantizer's level index and the
// multiport switch's chosen input. Level k holds for lower(k) <= u <= upper(k), where
//   lower(k) = (k - offset) * q,  upper(k) = (k + 1 - offset) * q
// (offset 0: floor levels [k q, (k+1) q); offset 0.5: round levels [(k-1/2) q, (k+1/2) q]),
// and k is clipped to [min, max] (the outer edges of the end levels are never crossed).
// Two zero crossings per element: u - lower(k) and u - upper(k) of the current level, each never
// exactly zero (0 counts as inside the level: +1 for the lower edge, -1 for the upper), so the
// solver stops exactly where u leaves the level, with u strictly outside it (see
// blocks/math/crossing_side.h for why the functions avoid an exact zero).
#pragma once

#include <algorithm>
#include <cmath>

namespace rigflow {

struct Levels {
  double q = 1.0;       // level spacing
  double offset = 0.0;  // 0: floor levels, 0.5: round levels
  int min = -1000000000, max = 1000000000;

  double lower(int k) const { return (k - offset) * q; }
  double upper(int k) const { return (k + 1 - offset) * q; }

  // update_modes: the level of `u`, floor(u/q) or round(u/q) (ties away from zero), clipped.
  int level_of(double u, int current) const {
    if (std::isnan(u)) return current;  // the simulator reports the NaN
    const double ratio = std::clamp(u / q, static_cast<double>(min), static_cast<double>(max));
    int k = static_cast<int>(offset == 0.0 ? std::floor(ratio) : std::round(ratio));
    // Agree with the zero-crossing functions' arithmetic, which may round differently from u/q.
    if (k < max && u > upper(k)) ++k;
    else if (k > min && u < lower(k)) --k;
    return k;
  }

  // calc_zero_crossings: the two functions of level `level` (constants at a clipped end).
  void crossings(double u, int level, double* z) const {
    const double below = u - lower(level), above = u - upper(level);
    z[0] = level > min && below != 0.0 ? below : 1.0;
    z[1] = level < max && above != 0.0 ? above : -1.0;
  }
};

}  // namespace rigflow
