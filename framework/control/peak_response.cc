#include "framework/control/peak_response.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>
#include <unsupported/Eigen/MatrixFunctions>

namespace rigflow::control {

PeakCoefficients peak_coefficients(const Eigen::MatrixXd& Acl, int row) {
  const Eigen::Index n = Acl.rows();
  if (n == 0 || Acl.cols() != n) throw std::invalid_argument("peak coefficients: the matrix must be square");
  if (row < 0 || row >= n)
    throw std::invalid_argument("peak coefficients: row must lie in [0, " + std::to_string(n) + ")");
  const Eigen::VectorXcd poles = Acl.eigenvalues();
  double slowest = std::numeric_limits<double>::infinity(), fastest = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(poles[i].real() < 0))
      throw std::invalid_argument("peak coefficients: the matrix is not stable (eigenvalue with real part " +
                                  std::to_string(poles[i].real()) + ")");
    slowest = std::min(slowest, -poles[i].real());
    fastest = std::max(fastest, std::abs(poles[i]));
  }
  // Horizon: the slowest mode decays by exp(-40) (~4e-18); a polynomial factor from repeated
  // eigenvalues or a large transient growth is far smaller than that margin for sane systems.
  const double horizon = 40.0 / slowest;
  // Grid step: a small fraction of the fastest time scale, bounded so the grid stays affordable.
  const int max_points = 200000;
  const double step = std::max(0.02 / fastest, horizon / max_points);
  const int points = static_cast<int>(std::ceil(horizon / step)) + 1;

  // Row `row` of exp(Acl t_k), marched with the exact one-step propagator exp(Acl h).
  const Eigen::MatrixXd propagator = (Acl * step).exp();
  Eigen::MatrixXd values(points, n);
  Eigen::RowVectorXd current = Eigen::RowVectorXd::Unit(n, row);
  for (int k = 0; k < points; ++k) {
    values.row(k) = current.cwiseAbs();
    current = current * propagator;
  }
  auto entry = [&](double t, Eigen::Index column) {
    const Eigen::MatrixXd transition = (Acl * t).exp();  // evaluate first: exp() is a lazy return value
    return std::abs(transition(row, column));
  };

  PeakCoefficients result;
  result.coefficients.resize(n);
  result.times.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double grid_max = values.col(j).maxCoeff();
    double best = -1, best_time = 0;
    // Refine the grid-local maxima close to the largest (two peaks of nearly equal height could
    // swap once refined), but only the few highest: a lightly damped mode has thousands of
    // near-equal peaks, and refining each costs a hundred matrix exponentials.
    std::vector<int> peaks;
    for (int k = 0; k < points; ++k) {
      const double v = values(k, j);
      const bool local = (k == 0 || v >= values(k - 1, j)) && (k == points - 1 || v >= values(k + 1, j));
      if (local && v >= 0.9 * grid_max) peaks.push_back(k);
    }
    const size_t kPeaksRefined = 8;
    if (peaks.size() > kPeaksRefined) {
      std::partial_sort(peaks.begin(), peaks.begin() + kPeaksRefined, peaks.end(),
                        [&](int p, int q) { return values(p, j) > values(q, j); });
      peaks.resize(kPeaksRefined);
    }
    for (const int k : peaks) {
      const double v = values(k, j);
      // Golden-section search for the maximum of |F(t)_(row, j)| on [t_(k-1), t_(k+1)].
      double a = std::max(0, k - 1) * step, b = std::min(points - 1, k + 1) * step;
      const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
      double c = b - ratio * (b - a), d = a + ratio * (b - a);
      double fc = entry(c, j), fd = entry(d, j);
      for (int iteration = 0; iteration < 100 && b - a > 1e-12 * std::max(1.0, b); ++iteration) {
        if (fc > fd) {
          b = d;
          d = c;
          fd = fc;
          c = b - ratio * (b - a);
          fc = entry(c, j);
        } else {
          a = c;
          c = d;
          fc = fd;
          d = a + ratio * (b - a);
          fd = entry(d, j);
        }
      }
      // The maximum may sit at an end of the bracket (t = 0 for the diagonal entry).
      const double candidates[3][2] = {{0.5 * (a + b), entry(0.5 * (a + b), j)},
                                       {std::max(0, k - 1) * step, values(std::max(0, k - 1), j)},
                                       {k * step, v}};
      for (const auto& candidate : candidates)
        if (candidate[1] > best) {
          best = candidate[1];
          best_time = candidate[0];
        }
    }
    result.coefficients[j] = best;
    result.times[j] = best_time;
  }
  return result;
}

}  // namespace rigflow::control
