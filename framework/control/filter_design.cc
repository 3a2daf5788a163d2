#include "framework/control/filter_design.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include "framework/values.h"

namespace rigflow {

namespace {

using Complex = std::complex<double>;

// The poles of the order-N Butterworth prototype with cutoff 1, in the left half plane; each
// complex pair once (the one with positive imaginary part), a real pole (odd N) last.
std::vector<Complex> prototype_poles(int order) {
  std::vector<Complex> poles;
  for (int k = 0; k < order; ++k) {
    const Complex p = std::polar(1.0, M_PI * (2.0 * k + order + 1) / (2.0 * order));
    if (p.imag() > 1e-12) poles.push_back(p);
  }
  if (order % 2 == 1) poles.emplace_back(-1.0, 0.0);
  return poles;
}

// Coefficients of a polynomial in s from its roots: highest power first.
Eigen::VectorXd polynomial(const std::vector<Complex>& roots) {
  std::vector<Complex> c{1.0};
  for (const Complex& r : roots) {
    c.push_back(0.0);
    for (size_t i = c.size() - 1; i > 0; --i) c[i] -= r * c[i - 1];
  }
  Eigen::VectorXd out(static_cast<Eigen::Index>(c.size()));
  for (size_t i = 0; i < c.size(); ++i) out[static_cast<Eigen::Index>(i)] = c[i].real();
  return out;
}

void require(const std::string& problem) {
  if (!problem.empty()) throw std::invalid_argument(problem);
}

}  // namespace

std::string filter_design_problem(int order, double frequency_hz, double period) {
  if (order < 1 || order > 8) return "the order must lie in 1..8, not " + std::to_string(order);
  if (!(std::isfinite(frequency_hz) && frequency_hz > 0.0)) return "the frequency must be positive";
  if (period > 0.0 && frequency_hz >= 0.5 / period)
    return "the frequency " + number_text(frequency_hz) + " Hz is at or above the Nyquist frequency " +
           number_text(0.5 / period) + " Hz of the period " + number_text(period) + " s";
  return "";
}

AnalogFilter butterworth_analog(FilterKind kind, int order, double cutoff) {
  require(filter_design_problem(order, cutoff, 0.0));
  std::vector<Complex> roots;
  for (int k = 0; k < order; ++k) roots.push_back(cutoff * std::polar(1.0, M_PI * (2.0 * k + order + 1) / (2.0 * order)));
  AnalogFilter f;
  f.den = polynomial(roots);
  // The pole set is its own image under p -> cutoff^2 / p, so the high-pass has the same
  // denominator, and s^N over it.
  f.num = Eigen::VectorXd::Zero(order + 1);
  f.num[0] = kind == FilterKind::kHighPass ? 1.0 : 0.0;
  if (kind == FilterKind::kLowPass) f.num = Eigen::VectorXd::Constant(1, f.den[order]);  // unit DC gain
  return f;
}

AnalogFilter notch_analog(double center, double quality) {
  if (!(center > 0.0 && std::isfinite(center))) throw std::invalid_argument("the frequency must be positive");
  if (!(quality > 0.0 && std::isfinite(quality))) throw std::invalid_argument("the quality factor must be positive");
  AnalogFilter f;
  f.num = Eigen::Vector3d(1.0, 0.0, center * center);
  f.den = Eigen::Vector3d(1.0, center / quality, center * center);
  return f;
}

Eigen::MatrixXd butterworth_sections(FilterKind kind, int order, double cutoff_hz, double period) {
  require(filter_design_problem(order, cutoff_hz, period));
  const double warped = 2.0 / period * std::tan(M_PI * cutoff_hz * period);
  const double half = 0.5 * period;
  const std::vector<Complex> poles = prototype_poles(order);
  Eigen::MatrixXd sections(static_cast<Eigen::Index>(poles.size()), 6);
  const double zero_side = kind == FilterKind::kLowPass ? 1.0 : -1.0;  // zeros at z = -zero_side
  for (size_t i = 0; i < poles.size(); ++i) {
    const Complex p = warped * poles[i];
    const Complex z = (1.0 + p * half) / (1.0 - p * half);
    Eigen::RowVectorXd row(6);
    if (std::abs(p.imag()) > 0.0) {
      const double a1 = -2.0 * z.real(), a2 = std::norm(z);
      // The gain where it is unity: z = 1 for a low-pass, z = -1 for a high-pass.
      const double gain = (1.0 + zero_side * a1 + a2) / 4.0;
      row << gain, 2.0 * zero_side * gain, gain, 1.0, a1, a2;
    } else {
      const double a1 = -z.real();
      const double gain = (1.0 + zero_side * a1) / 2.0;
      row << gain, zero_side * gain, 0.0, 1.0, a1, 0.0;
    }
    sections.row(static_cast<Eigen::Index>(i)) = row;
  }
  return sections;
}

Eigen::MatrixXd notch_sections(double center_hz, double quality, double period) {
  require(filter_design_problem(2, center_hz, period));
  if (!(quality > 0.0 && std::isfinite(quality))) throw std::invalid_argument("the quality factor must be positive");
  // Tustin of the analog notch with its centre prewarped: s = k (z - 1)/(z + 1), k = 2/T, w = the
  // prewarped centre. Numerator k^2 (z-1)^2 + w^2 (z+1)^2, denominator the same plus k (w/Q) (z^2 - 1).
  const double k = 2.0 / period, w = k * std::tan(M_PI * center_hz * period), bw = w / quality;
  const double b0 = k * k + w * w, b1 = 2.0 * (w * w - k * k);
  const double a0 = k * k + k * bw + w * w, a2 = k * k - k * bw + w * w;
  Eigen::MatrixXd row(1, 6);
  row << b0 / a0, b1 / a0, b0 / a0, 1.0, b1 / a0, a2 / a0;
  return row;
}

}  // namespace rigflow
