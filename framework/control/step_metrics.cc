#include "framework/control/step_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rigflow::control {
namespace step_metrics_detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The time where the line between samples k-1 and k meets `level`.
double crossing(const std::vector<double>& t, const std::vector<double>& v, size_t k, double level) {
  const double dv = v[k] - v[k - 1];
  if (dv == 0) return t[k];
  return t[k - 1] + (level - v[k - 1]) / dv * (t[k] - t[k - 1]);
}

// The first sample index from `start` where sign (y - level) >= 0, or y.size().
size_t first_reaching(const std::vector<double>& y, size_t start, double level, double sign) {
  for (size_t k = start; k < y.size(); ++k)
    if (sign * (y[k] - level) >= 0) return k;
  return y.size();
}

}  // namespace step_metrics_detail

std::optional<double> first_change_time(const std::vector<double>& t, const std::vector<double>& reference) {
  for (size_t k = 1; k < reference.size() && k < t.size(); ++k)
    if (reference[k] != reference[0]) return t[k];
  return std::nullopt;
}

StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double step_time,
                         const std::vector<double>& reference, const StepMetricsOptions& options) {
  if (t.size() != y.size() || (!reference.empty() && reference.size() != y.size()))
    throw std::invalid_argument("step metrics: the times, the signal and the reference differ in length");
  size_t start = 0;  // the last sample at or before the step
  while (start + 1 < t.size() && t[start + 1] <= step_time) ++start;
  if (t.size() < start + 3) throw std::invalid_argument("step metrics: fewer than 3 samples from the step on");
  StepMetrics m;
  m.step_time = step_time;
  m.initial_value = y[start];
  m.final_value = y.back();
  const double size = m.final_value - m.initial_value;
  if (!(std::abs(size) > 1e-12 * std::max(1.0, std::abs(m.final_value))))
    throw std::invalid_argument("step metrics: the signal ends where it was at the step (" +
                                std::to_string(m.initial_value) + "): no step to measure");
  const double sign = size > 0 ? 1.0 : -1.0, amplitude = std::abs(size);

  // Rise: the first passages of the two levels.
  const double low = m.initial_value + options.rise_low * size, high = m.initial_value + options.rise_high * size;
  const size_t k_low = step_metrics_detail::first_reaching(y, start, low, sign);
  const size_t k_high = step_metrics_detail::first_reaching(y, k_low, high, sign);
  auto passage = [&](size_t k, double level) {
    return k == start ? t[k] : step_metrics_detail::crossing(t, y, k, level);
  };
  m.rise_time = m.settling_min = m.settling_max = step_metrics_detail::kNaN;
  if (k_high < y.size()) {
    m.rise_time = passage(k_high, high) - passage(k_low, low);
    const auto [lo, hi] = std::minmax_element(y.begin() + k_high, y.end());
    m.settling_min = *lo, m.settling_max = *hi;
  }

  // Settling: the last sample outside the band, and where the error then enters it.
  const double band = options.settling_band * amplitude;
  std::vector<double> error(y.size());
  for (size_t k = 0; k < y.size(); ++k) error[k] = std::abs(y[k] - m.final_value);
  size_t last_outside = y.size();
  for (size_t k = y.size(); k-- > start;)
    if (error[k] > band) {
      last_outside = k;
      break;
    }
  if (last_outside == y.size())
    m.settling_time = 0;
  else if (last_outside + 1 == y.size())
    m.settling_time = step_metrics_detail::kNaN;
  else
    m.settling_time = step_metrics_detail::crossing(t, error, last_outside + 1, band) - step_time;

  // Peak in the step's direction, refined by a parabola through its neighbours.
  size_t k_peak = start;
  for (size_t k = start; k < y.size(); ++k)
    if (sign * (y[k] - y[k_peak]) > 0) k_peak = k;
  m.peak = y[k_peak], m.peak_time = t[k_peak];
  if (k_peak > start && k_peak + 1 < y.size()) {
    const double t0 = t[k_peak - 1], t1 = t[k_peak], t2 = t[k_peak + 1];
    const double y0 = y[k_peak - 1], y1 = y[k_peak], y2 = y[k_peak + 1];
    // Lagrange parabola through the three points; its vertex, if it lies between them.
    const double d01 = (y1 - y0) / (t1 - t0), d12 = (y2 - y1) / (t2 - t1), curvature = (d12 - d01) / (t2 - t0);
    if (curvature * sign < 0) {
      const double vertex = 0.5 * (t0 + t1) - d01 / (2 * curvature);
      if (vertex > t0 && vertex < t2) {
        m.peak_time = vertex;
        m.peak = y1 + d01 * (vertex - t1) + curvature * (vertex - t0) * (vertex - t1);
      }
    }
  }
  m.peak_time -= step_time;
  m.overshoot = std::max(0.0, 100.0 * sign * (m.peak - m.final_value) / amplitude);
  double against = 0;
  for (size_t k = start; k < y.size(); ++k) against = std::max(against, sign * (m.initial_value - y[k]));
  m.undershoot = 100.0 * against / amplitude;
  if (!reference.empty()) m.steady_state_error = reference.back() - y.back();
  return m;
}

}  // namespace rigflow::control
