// The pendulum's energy from first principles, independent of the block's mass matrix: shared by
// tlip_test.cc (conservation) and tlip_stops_test.cc (the impacts' momentum and energy).
#pragma once

#include <cmath>

#include "blocks/plants/tlip.h"

namespace rigflow::testing {

// Energy of the pendulum from first principles: point masses m1 (middle of the lower link),
// m2 (the joint), m3 (middle of the upper link), m4 (end of the upper link), plus rotational
// inertias J1, J2 turning with theta1, J3, J4 with theta1 + theta2 and Jm with theta2.
inline double cartesian_energy(const TlipParameters& p, double theta1, double rate1, double theta2, double rate2) {
  const double absolute = theta1 + theta2, absolute_rate = rate1 + rate2;
  struct Point {
    double mass, along_lower, along_upper;
  };
  const Point points[] = {{p.m1, p.l1 / 2, 0}, {p.m2, p.l1, 0}, {p.m3, p.l1, p.l2 / 2}, {p.m4, p.l1, p.l2}};
  double energy = 0;
  for (const Point& q : points) {
    const double horizontal_velocity =
        q.along_lower * std::cos(theta1) * rate1 + q.along_upper * std::cos(absolute) * absolute_rate;
    const double vertical_velocity =
        -q.along_lower * std::sin(theta1) * rate1 - q.along_upper * std::sin(absolute) * absolute_rate;
    const double height = q.along_lower * std::cos(theta1) + q.along_upper * std::cos(absolute);
    energy += 0.5 * q.mass * (horizontal_velocity * horizontal_velocity + vertical_velocity * vertical_velocity) +
              q.mass * p.g * height;
  }
  energy += 0.5 * (p.J1 + p.J2) * rate1 * rate1 + 0.5 * (p.J3 + p.J4) * absolute_rate * absolute_rate +
            0.5 * p.Jm * rate2 * rate2;
  return energy;
}

}  // namespace rigflow::testing
