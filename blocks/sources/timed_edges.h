// Sources whose output changes branch at instants known in advance (pulse, square,
// repeating_sequence) keep one mode: how many of those instants have passed. Their zero crossing
// is `t - edge_time(mode)`, so CVODE stops on the next one; and update_modes counts the instants
// again with the same edge_time arithmetic, so at the time CVODE returns (where that crossing
// has just become >= 0) the count is already the new one. Between events the mode is frozen and
// the branch is extended smoothly past its edge, like saturation's.
#pragma once

#include <algorithm>
#include <climits>
#include <cmath>

namespace rigflow {

// The number of edges at or before `t`: the m with edge_time(m - 1) <= t < edge_time(m).
// `estimate` (from a division, possibly off by one either way) keeps the search short.
template <class EdgeTime>
int edges_passed(double t, double estimate, const EdgeTime& edge_time) {
  // A mode is an int; a source with more than a billion edges in one run is not meaningful.
  int m = static_cast<int>(std::clamp(std::floor(estimate), 0.0, static_cast<double>(INT_MAX / 2)));
  while (edge_time(m) <= t && m < INT_MAX / 2) ++m;
  while (m > 0 && edge_time(m - 1) > t) --m;
  return m;
}

}  // namespace rigflow
