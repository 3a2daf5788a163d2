#include "framework/plot/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rigflow::plot {

double nice_step(double raw_step) {
  const double exponent = std::floor(std::log10(raw_step));
  const double power = std::pow(10.0, exponent);
  const double fraction = raw_step / power;  // in [1, 10)
  // 1e-9 tolerance: raw steps like 0.2 arrive as 0.20000000000000001
  for (double nice : {1.0, 2.0, 5.0})
    if (fraction <= nice * (1 + 1e-9)) return nice * power;
  return 10.0 * power;
}

Ticks nice_ticks(double lo, double hi, int target) {
  Ticks ticks;
  if (!(hi > lo) || target < 1) return ticks;
  ticks.step = nice_step((hi - lo) / target);
  const double tolerance = ticks.step * 1e-9;
  const double first = std::ceil((lo - tolerance) / ticks.step);
  const double last = std::floor((hi + tolerance) / ticks.step);
  for (double k = first; k <= last; ++k) {
    double v = k * ticks.step;  // multiples, not accumulation: no drift
    if (std::abs(v) < tolerance) v = 0.0;
    ticks.values.push_back(v);
  }
  ticks.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(ticks.step) + 1e-9)));
  return ticks;
}

std::pair<double, double> padded_range(double lo, double hi, double margin) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (hi <= lo) {
    const double half = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
    return {lo - half, lo + half};
  }
  const double pad = (hi - lo) * margin;
  return {lo - pad, hi + pad};
}

std::string tick_label(double value, int decimals) {
  char text[64];
  const double magnitude = std::abs(value);
  if (value == 0.0) return "0";
  if (magnitude >= 1e6 || decimals > 6) {
    std::snprintf(text, sizeof text, "%.3g", value);
  } else {
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
  }
  std::string label = text;
  // an all-zero label of a tiny negative value ("-0.00") is zero
  if (label.find_first_not_of("-0.") == std::string::npos) return "0";
  if (label[0] == '-') label = "\u2212" + label.substr(1);
  return label;
}

}  // namespace rigflow::plot
