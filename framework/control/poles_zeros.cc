#include "framework/control/poles_zeros.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rigflow::control {
namespace poles_zeros_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kBoundaryTolerance = 1e-7;  // relative, see the header

PoleDescription describe(std::complex<double> pole, double period) {
  PoleDescription d{pole, 0, kNaN, kInf, std::abs(pole)};
  if (period > 0 && pole == 0.0) {  // z = 0: a mode gone in one sample, s = -inf
    d.natural_frequency = kInf, d.damping = 1, d.time_constant = 0;
    return d;
  }
  const std::complex<double> s = period > 0 ? std::log(pole) / period : pole;
  d.natural_frequency = std::abs(s);
  if (d.natural_frequency > 0) d.damping = -s.real() / d.natural_frequency;
  if (s.real() != 0) d.time_constant = -1.0 / s.real();
  return d;
}

// How far outside the stability region: Re p, or |z| - 1.
double outside(std::complex<double> pole, double period) { return period > 0 ? std::abs(pole) - 1.0 : pole.real(); }

// Each pole once, a conjugate pair as its member with Im >= 0.
std::string pole_list(const std::vector<std::complex<double>>& poles) {
  std::string text;
  for (const auto& p : poles) {
    if (p.imag() < 0) continue;
    text += (text.empty() ? "" : ", ") + pole_text(p);
  }
  return text;
}

std::string count_text(size_t count, const std::string& what) {
  return std::to_string(count) + (count == 1 ? " pole " : " poles ") + what;
}

// Boundary poles repeated with fewer eigenvectors than their multiplicity (a Jordan block): the
// mode grows like t^k. Returns those poles.
std::vector<std::complex<double>> defective(const Eigen::MatrixXd& A, const std::vector<std::complex<double>>& boundary,
                                            double tolerance) {
  std::vector<std::complex<double>> growing;
  std::vector<bool> done(boundary.size(), false);
  const Eigen::Index n = A.rows();
  for (size_t i = 0; i < boundary.size(); ++i) {
    if (done[i]) continue;
    int multiplicity = 0;
    for (size_t j = i; j < boundary.size(); ++j)
      if (!done[j] && std::abs(boundary[j] - boundary[i]) <= 1e3 * tolerance) done[j] = true, ++multiplicity;
    if (multiplicity < 2) continue;
    const Eigen::MatrixXcd shifted = A.cast<std::complex<double>>() - boundary[i] * Eigen::MatrixXcd::Identity(n, n);
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXcd>(shifted).singularValues();
    const double floor = 1e-6 * std::max(1.0, sigma[0]);
    const int eigenvectors = static_cast<int>((sigma.array() <= floor).count());
    if (eigenvectors < multiplicity)
      for (int k = 0; k < multiplicity; ++k) growing.push_back(boundary[i]);
  }
  return growing;
}

}  // namespace poles_zeros_detail

std::string pole_text(std::complex<double> p) {
  std::ostringstream out;
  out.precision(6);
  // A part below 1e-12 of the whole is rounding (a pole on the imaginary axis): written as 0.
  const double real = std::abs(p.real()) <= 1e-12 * std::abs(p) ? 0.0 : p.real();
  if (real >= 0) out << "+";
  out << real;
  if (p.imag() != 0) out << " ± " << std::abs(p.imag()) << "i";
  return out.str();
}

PoleReport describe_poles(const Eigen::MatrixXd& A, double sample_period) {
  if (A.rows() != A.cols()) throw std::invalid_argument("describe_poles: A must be square");
  PoleReport report;
  report.sample_period = sample_period;
  const bool discrete = sample_period > 0;
  const std::string region = discrete ? "outside the unit circle" : "in the right half-plane";
  const std::string boundary = discrete ? "on the unit circle" : "on the imaginary axis";
  if (A.rows() == 0) {
    report.verdict = "stable (no states)";
    return report;
  }
  const Eigen::VectorXcd eigenvalues = A.eigenvalues();
  double scale = 1;
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) scale = std::max(scale, std::abs(eigenvalues[i]));
  const double tolerance = poles_zeros_detail::kBoundaryTolerance * (discrete ? 1.0 : scale);
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
    report.poles.push_back(poles_zeros_detail::describe(eigenvalues[i], sample_period));
    const double distance = poles_zeros_detail::outside(eigenvalues[i], sample_period);
    if (distance > tolerance)
      report.unstable_poles.push_back(eigenvalues[i]);
    else if (distance >= -tolerance)
      report.boundary_poles.push_back(eigenvalues[i]);
  }
  std::sort(report.poles.begin(), report.poles.end(), [](const PoleDescription& a, const PoleDescription& b) {
    if (a.natural_frequency != b.natural_frequency) return a.natural_frequency < b.natural_frequency;
    return a.pole.imag() > b.pole.imag();
  });
  const auto growing = poles_zeros_detail::defective(A, report.boundary_poles, tolerance);
  if (!report.unstable_poles.empty() || !growing.empty()) {
    report.stability = Stability::kUnstable;
    report.verdict = "unstable: ";
    if (!report.unstable_poles.empty())
      report.verdict += poles_zeros_detail::count_text(report.unstable_poles.size(), region) + " (" +
                        poles_zeros_detail::pole_list(report.unstable_poles) + ")";
    if (!growing.empty())
      report.verdict += std::string(report.unstable_poles.empty() ? "" : "; ") + "a repeated pole " + boundary +
                        " without as many eigenvectors, a mode growing like a power of t (" +
                        poles_zeros_detail::pole_list(growing) + ", " + std::to_string(growing.size()) + " times)";
    report.unstable_poles.insert(report.unstable_poles.end(), growing.begin(), growing.end());
  } else if (!report.boundary_poles.empty()) {
    report.stability = Stability::kMarginal;
    report.verdict = "marginal: " + poles_zeros_detail::count_text(report.boundary_poles.size(), boundary) + " (" +
                     poles_zeros_detail::pole_list(report.boundary_poles) + "), none " + region;
  } else {
    report.verdict =
        discrete ? "stable: every pole inside the unit circle" : "stable: every pole in the left half-plane";
  }
  return report;
}

std::vector<std::complex<double>> transmission_zeros(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                     const Eigen::MatrixXd& C, const Eigen::MatrixXd& D) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (A.cols() != n || B.rows() != n || C.rows() != m || C.cols() != n || D.rows() != m || D.cols() != m)
    throw std::invalid_argument("transmission zeros: need as many outputs as inputs (C " + std::to_string(C.rows()) +
                                "x" + std::to_string(C.cols()) + ", B " + std::to_string(B.rows()) + "x" +
                                std::to_string(B.cols()) + ")");
  Eigen::MatrixXd pencil(n + m, n + m), weight = Eigen::MatrixXd::Zero(n + m, n + m);
  pencil << A, B, C, D;
  weight.topLeftCorner(n, n).setIdentity();
  std::vector<std::complex<double>> zeros;
  if (n == 0) return zeros;
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> qz(pencil, weight, false);
  // An infinite eigenvalue has beta zero to rounding: keep those whose value is below 1e8 times
  // the pencil's size, far beyond any zero a model of physical size has.
  const double limit = 1e8 * std::max(1.0, pencil.norm());
  for (Eigen::Index i = 0; i < n + m; ++i) {
    const std::complex<double> alpha = qz.alphas()[i];
    const double beta = qz.betas()[i];
    if (std::abs(beta) * limit > std::abs(alpha)) zeros.push_back(alpha / beta);
  }
  std::sort(zeros.begin(), zeros.end(), [](auto a, auto b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) < std::abs(b) : a.imag() > b.imag();
  });
  return zeros;
}

}  // namespace rigflow::control
