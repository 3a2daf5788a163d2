// The chirp block. Its zero crossings are found by bisection on the block's own output and
// compared with the times where the phase law reaches n*pi, solved in closed form here (the
// roots of a quadratic for the linear sweep, of an exponential for the logarithmic one).
#include "blocks/sources/chirp.h"

#include <cmath>
#include <vector>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

double output_at(BlockEvaluator& evaluator, double t) {
  evaluator.set_time(t);
  return evaluator.output(0)[0];
}

// The sign changes of the output over [0, t_end], each refined by bisection.
std::vector<double> zero_crossings(const Chirp& block, double t_end, double step) {
  BlockEvaluator evaluator(block);
  std::vector<double> roots;
  double t0 = step, y0 = output_at(evaluator, t0);  // skip the root at t = 0
  for (double t1 = 2 * step; t1 <= t_end; t1 += step) {
    const double y1 = output_at(evaluator, t1);
    if ((y0 < 0) != (y1 < 0)) {
      double lo = t0, hi = t1;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((output_at(evaluator, mid) < 0) == (y0 < 0) ? lo : hi) = mid;
      }
      roots.push_back(0.5 * (lo + hi));
    }
    t0 = t1;
    y0 = y1;
  }
  return roots;
}

TEST(Chirp, LinearSweepCrossesZeroWhereThePhaseIsAMultipleOfPi) {
  const double f0 = 0.5, f1 = 4.0, T = 3.0;
  const Chirp block(2.0, 0.0, f0, f1, T, Chirp::Sweep::kLinear);
  const std::vector<double> roots = zero_crossings(block, 4.0, 1e-3);
  // 2 pi (f0 t + a t^2) = n pi with a = (f1 - f0) / (2 T): a t^2 + f0 t - n / 2 = 0.
  const double a = (f1 - f0) / (2 * T);
  ASSERT_GT(roots.size(), 20u);
  for (size_t i = 0; i < roots.size(); ++i) {
    const double n = static_cast<double>(i + 1);
    EXPECT_NEAR(roots[i], (-f0 + std::sqrt(f0 * f0 + 2 * a * n)) / (2 * a), 1e-9) << "crossing " << n;
  }
  // Past the sweep time the frequency keeps rising at the same rate: 4 + 3.5/3 Hz at t = 4 s.
  const double last = roots.back(), before = roots[roots.size() - 2];
  EXPECT_NEAR(1.0 / (2.0 * (last - before)), f0 + (f1 - f0) * 0.5 * (last + before) / T, 0.01);
}

TEST(Chirp, LogarithmicSweepCrossesZeroWhereThePhaseIsAMultipleOfPi) {
  const double f0 = 1.0, f1 = 8.0, T = 2.0;
  const Chirp block(1.0, 0.0, f0, f1, T, Chirp::Sweep::kLogarithmic);
  const std::vector<double> roots = zero_crossings(block, 2.0, 1e-3);
  // 2 pi f0 T (k^(t/T) - 1) / ln k = n pi, k = f1 / f0: t = T ln(1 + n ln k / (2 f0 T)) / ln k.
  const double ln_k = std::log(f1 / f0);
  ASSERT_GT(roots.size(), 10u);
  for (size_t i = 0; i < roots.size(); ++i) {
    const double n = static_cast<double>(i + 1);
    EXPECT_NEAR(roots[i], T * std::log(1.0 + n * ln_k / (2 * f0 * T)) / ln_k, 1e-9) << "crossing " << n;
  }
}

TEST(Chirp, AddsTheBiasAndStartsAtItsValue) {
  const Chirp block(3.0, 0.5, 1.0, 1.0, 1.0, Chirp::Sweep::kLogarithmic);  // no sweep: a plain sine
  BlockEvaluator evaluator(block);
  EXPECT_EQ(output_at(evaluator, 0.0), 0.5);
  EXPECT_NEAR(output_at(evaluator, 0.25), 3.5, 1e-12);  // a quarter period of 1 Hz
}

TEST(Chirp, RefusesBadSweeps) {
  EXPECT_THROW(Chirp(1, 0, 1, 2, 0.0, Chirp::Sweep::kLinear), std::invalid_argument);
  EXPECT_THROW(Chirp(1, 0, -1, 2, 1.0, Chirp::Sweep::kLinear), std::invalid_argument);
  EXPECT_THROW(Chirp(1, 0, 0, 2, 1.0, Chirp::Sweep::kLogarithmic), std::invalid_argument);
  EXPECT_NE(load_error("rigflow: 1\nname: c\nblocks:\n  u: {type: chirp, sweep: cubic}\n").find("linear or logarithmic"),
            std::string::npos);
}

}  // namespace
}  // namespace rigflow::testing
