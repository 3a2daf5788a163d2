#include "framework/control/loop_margins.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "framework/control/frequency_response.h"

namespace rigflow::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegrees = 180.0 / std::numbers::pi;

bool finite(std::complex<double> z) { return std::isfinite(z.real()) && std::isfinite(z.imag()); }

// |S| and |T| at L; a pole of L (an infinite value) gives S = 0, T = 1.
double sensitivity(std::complex<double> L) { return finite(L) ? 1.0 / std::abs(1.0 + L) : 0.0; }
double complementary(std::complex<double> L) { return finite(L) ? std::abs(L / (1.0 + L)) : 1.0; }
// |S - T| = |(1 - L) / (1 + L)|; 1 at a pole of L (S = 0, T = 1).
double sensitivity_difference(std::complex<double> L) { return finite(L) ? std::abs((1.0 - L) / (1.0 + L)) : 1.0; }

// The midpoint used by every refinement: geometric on a log grid, arithmetic from w = 0.
double middle(double low, double high) { return low > 0 ? std::sqrt(low * high) : 0.5 * (low + high); }

// Bisects [low, high], on whose ends `side` differs, to the last bits of w.
template <class Side>
double bisect(double low, double high, Side side) {
  const bool low_side = side(low);
  for (int i = 0; i < 200 && high - low > 4 * std::numeric_limits<double>::epsilon() * high; ++i) {
    const double w = middle(low, high);
    (side(w) == low_side ? low : high) = w;
  }
  return middle(low, high);
}

// The maximum of f on [low, high] by golden-section search in log w, from a grid maximum inside.
template <class F>
std::pair<double, double> refine_peak(double low, double high, F f) {
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = std::log(low), b = std::log(high);
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = f(std::exp(c)), fd = f(std::exp(d));
  for (int i = 0; i < 100 && b - a > 1e-13; ++i) {
    if (fc > fd) {
      b = d, d = c, fd = fc;
      c = b - ratio * (b - a), fc = f(std::exp(c));
    } else {
      a = c, c = d, fc = fd;
      d = a + ratio * (b - a), fd = f(std::exp(d));
    }
  }
  const double w = std::exp(0.5 * (a + b));
  return {f(w), w};
}

}  // namespace

std::pair<double, double> frequency_band(const Eigen::VectorXcd& roots) {
  double smallest = kInf, largest = 0;
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    const double size = std::abs(roots[i]);
    if (!(size > 1e-12) || !std::isfinite(size)) continue;  // integrators sit at 0
    smallest = std::min(smallest, size);
    largest = std::max(largest, size);
  }
  if (largest == 0) return {0.01, 100.0};
  return {0.01 * smallest, 100.0 * largest};
}

int grid_points(double w_min, double w_max) {
  return std::max(1000, static_cast<int>(std::ceil(200.0 * std::log10(w_max / w_min))) + 1);
}

std::vector<double> adaptive_grid(const Eigen::VectorXcd& roots) {
  const auto [w_min, w_max] = frequency_band(roots);
  const int points = grid_points(w_min, w_max);
  std::vector<double> grid(points);
  for (int i = 0; i < points; ++i) grid[i] = w_min * std::pow(w_max / w_min, static_cast<double>(i) / (points - 1));
  for (Eigen::Index r = 0; r < roots.size(); ++r) {
    const double wn = std::abs(roots[r]);
    if (!(wn > w_min && wn < w_max)) continue;
    const double zeta = std::abs(roots[r].real()) / wn;
    if (zeta >= 0.05) continue;
    const double step = std::max(zeta, 4e-6) * wn / 4;
    for (int k = -20; k <= 20; ++k)
      if (wn + k * step > 0) grid.push_back(wn + k * step);
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  return grid;
}

LoopMargins loop_margins(const FrequencyResponse& loop, double w_min, double w_max, int points) {
  if (!(w_min > 0 && w_max > w_min && std::isfinite(w_max)) || points < 2)
    throw std::invalid_argument("loop margins: need 0 < w_min < w_max < inf and at least 2 frequencies");
  std::vector<double> grid(points);
  for (int i = 0; i < points; ++i) grid[i] = w_min * std::pow(w_max / w_min, static_cast<double>(i) / (points - 1));
  return loop_margins(loop, grid);
}

LoopMargins loop_margins(const FrequencyResponse& loop, const std::vector<double>& grid) {
  const int points = static_cast<int>(grid.size());
  if (points < 2 || !(grid.front() > 0) || !std::isfinite(grid.back()) ||
      !std::is_sorted(grid.begin(), grid.end(), std::less_equal<double>()))
    throw std::invalid_argument("loop margins: need at least 2 ascending positive finite frequencies");
  const std::vector<double>& w = grid;
  std::vector<std::complex<double>> L(points);
  for (int i = 0; i < points; ++i) L[i] = loop(w[i]);
  LoopMargins m{};
  m.gain_margin = kInf, m.gain_margin_db = kInf, m.phase_crossover = kNaN;
  m.phase_margin = kInf, m.gain_crossover = kNaN, m.delay_margin = kInf;

  for (int i = 1; i < points; ++i) {
    if (!finite(L[i - 1]) || !finite(L[i])) continue;
    // Gain crossover: |L| passes 1.
    if ((std::abs(L[i - 1]) < 1) != (std::abs(L[i]) < 1))
      m.gain_crossovers.push_back(bisect(w[i - 1], w[i], [&](double x) { return std::abs(loop(x)) < 1; }));
    // Phase crossover: Im L changes sign on the negative real axis. A pole of L on the axis also
    // flips the sign, with |L| unbounded: the refined point must lie on the axis.
    if ((L[i - 1].imag() < 0) != (L[i].imag() < 0) && (L[i - 1].real() < 0 || L[i].real() < 0)) {
      const double x = bisect(w[i - 1], w[i], [&](double v) { return loop(v).imag() < 0; });
      const std::complex<double> at = loop(x);
      if (finite(at) && at.real() < 0 && std::abs(at.imag()) <= 1e-6 * std::abs(at)) m.phase_crossovers.push_back(x);
    }
  }
  for (double wc : m.gain_crossovers) {
    const double pm = std::arg(-loop(wc)) * kDegrees;  // (-180, 180]
    if (std::abs(pm) < std::abs(m.phase_margin)) m.phase_margin = pm, m.gain_crossover = wc;
    m.delay_margin = std::min(m.delay_margin, (pm < 0 ? pm + 360.0 : pm) / kDegrees / wc);
  }
  for (double wp : m.phase_crossovers) {
    const double gm = 1.0 / std::abs(loop(wp));
    if (std::abs(std::log(gm)) < std::abs(std::log(m.gain_margin))) m.gain_margin = gm, m.phase_crossover = wp;
  }
  m.gain_margin_db = 20.0 * std::log10(m.gain_margin);

  // The peaks: the grid's largest value, refined between its neighbours.
  auto peak = [&](auto f, double& value, double& frequency) {
    int best = 0;
    for (int i = 1; i < points; ++i)
      if (f(L[i]) > f(L[best])) best = i;
    value = f(L[best]), frequency = w[best];
    if (best > 0 && best + 1 < points) {
      const auto [v, x] = refine_peak(w[best - 1], w[best + 1], [&](double y) { return f(loop(y)); });
      if (v > value) value = v, frequency = x;
    }
  };
  peak(sensitivity, m.sensitivity_peak, m.sensitivity_peak_frequency);
  peak(complementary, m.complementary_sensitivity_peak, m.complementary_sensitivity_peak_frequency);
  double difference_peak = 0;
  peak(sensitivity_difference, difference_peak, m.disk_margin_frequency);
  m.disk_margin = difference_peak > 0 ? 2.0 / difference_peak : kInf;
  const double half = m.disk_margin / 2;
  m.disk_gain_margin_low = half >= 1 ? 0.0 : (1 - half) / (1 + half);
  m.disk_gain_margin_high = half >= 1 ? kInf : (1 + half) / (1 - half);
  m.disk_phase_margin = 2 * std::atan(half) * kDegrees;

  // Bandwidth: the first frequency where |T| falls below |T(0)| / sqrt 2.
  const std::complex<double> L0 = loop(0.0);
  const double T0 = finite(L0) ? complementary(L0) : 1.0;
  m.bandwidth = kNaN;
  if (std::isfinite(T0) && T0 > 0) {
    const double level = T0 / std::sqrt(2.0);
    auto below = [&](double x) { return complementary(loop(x)) < level; };
    double previous = 0.0;
    for (int i = 0; i < points; ++i) {
      if (complementary(L[i]) < level) {
        m.bandwidth = bisect(previous, w[i], below);
        break;
      }
      previous = w[i];
    }
  }
  return m;
}

namespace {

Eigen::VectorXcd model_roots(const SensitivityModel& S) {
  if (S.A.rows() == 0) return {};
  const Eigen::VectorXcd poles = S.A.eigenvalues();
  const double d = S.D(0, 0);
  if (!(std::abs(d) > 1e-12)) return poles;
  const Eigen::VectorXcd zeros = (S.A - S.B.col(0) * S.C.row(0) / d).eigenvalues();
  Eigen::VectorXcd roots(poles.size() + zeros.size());
  roots << poles, zeros;
  return roots;
}

void check_siso(const SensitivityModel& S) {
  const Eigen::Index n = S.A.rows();
  if (S.A.cols() != n || S.B.rows() != n || S.B.cols() != 1 || S.C.rows() != 1 || S.C.cols() != n ||
      S.D.rows() != 1 || S.D.cols() != 1)
    throw std::invalid_argument("loop margins: the sensitivity model must be single-input, single-output");
}

}  // namespace

std::complex<double> loop_response(const SensitivityModel& S, double w) {
  return 1.0 / siso_response(S.A, S.B, S.C, S.D, {0.0, w}) - 1.0;
}

std::vector<double> loop_grid(const SensitivityModel& S) {
  check_siso(S);
  return adaptive_grid(model_roots(S));
}

LoopMargins margins_from_sensitivity(const SensitivityModel& S) {
  check_siso(S);
  const FrequencyResponse loop = [&](double w) { return loop_response(S, w); };
  return loop_margins(loop, loop_grid(S));
}

bool loop_is_open(const SensitivityModel& S) {
  check_siso(S);
  const auto [w_min, w_max] = frequency_band(model_roots(S));
  const int points = grid_points(w_min, w_max);
  for (int i = 0; i < points; ++i) {
    const double w = w_min * std::pow(w_max / w_min, static_cast<double>(i) / (points - 1));
    if (std::abs(siso_response(S.A, S.B, S.C, S.D, {0.0, w}) - 1.0) > 1e-9) return false;
  }
  return std::abs(S.D(0, 0) - 1.0) <= 1e-9;
}

}  // namespace rigflow::control
