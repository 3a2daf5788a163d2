// Axis ticks at "nice" values: steps of 1, 2 or 5 times a power of ten, and tick labels
// printed with just the decimals the step needs. Pure arithmetic, no Qt.
#pragma once

#include <string>
#include <vector>

namespace rigflow::plot {

// The smallest step of the form {1, 2, 5} x 10^k that is >= raw_step (raw_step > 0).
double nice_step(double raw_step);

struct Ticks {
  double step = 0;
  std::vector<double> values;  // every multiple of step inside [lo, hi], ascending
  int decimals = 0;            // decimals that show every tick distinctly
};

// Ticks for the range [lo, hi] with about `target` intervals (at most target + 1 ticks
// inside the range is not guaranteed: the step is the nice value at or above range/target).
Ticks nice_ticks(double lo, double hi, int target);

// A display range for data spanning [lo, hi]: widened by `margin` (a fraction of the span)
// on both sides; a constant signal gets a range around its value.
std::pair<double, double> padded_range(double lo, double hi, double margin);

// "0.25", "-1.5" with a real minus sign (U+2212), "0" never "-0"; scientific ("1.5e-07")
// when the magnitudes would need more than 6 digits either side of the point.
std::string tick_label(double value, int decimals);

}  // namespace rigflow::plot
