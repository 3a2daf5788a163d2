// The noise block: each sample a pure function of (seed, element, index), and the statistics of
// 40,000 samples — mean, variance power/period and the lag-1 and lag-2 autocorrelations —
// within 4.5 standard errors of their expected values (each bound fails by chance with
// probability below 1e-5, so a failure means the generator is wrong, not unlucky).
#include "blocks/sources/noise.h"

#include <cmath>
#include <vector>

#include "framework/block_evaluator.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

std::vector<double> samples(const Noise& block, int n, double period, int element = 0) {
  BlockEvaluator evaluator(block);
  std::vector<double> out;
  for (int k = 0; k < n; ++k) {
    evaluator.set_time(k * period);
    out.push_back(evaluator.output(0)[element]);
  }
  return out;
}

TEST(Noise, HasTheMeanVarianceAndWhitenessItPromises) {
  const double power = 0.02, period = 0.005;  // variance 4
  const Noise block(vec({power}), period, 12345);
  const int n = 40000;
  const std::vector<double> x = samples(block, n, period);
  double mean = 0;
  for (double v : x) mean += v / n;
  double variance = 0;
  for (double v : x) variance += (v - mean) * (v - mean) / (n - 1);
  const double sigma2 = power / period;
  EXPECT_NEAR(mean, 0.0, 4.5 * std::sqrt(sigma2 / n));
  EXPECT_NEAR(variance / sigma2, 1.0, 4.5 * std::sqrt(2.0 / n));
  for (int lag : {1, 2}) {
    double c = 0;
    for (int k = lag; k < n; ++k) c += (x[k] - mean) * (x[k - lag] - mean);
    EXPECT_NEAR(c / (n - lag) / variance, 0.0, 4.5 / std::sqrt(n)) << "lag " << lag;
  }
}

TEST(Noise, IsNormalByItsTails) {
  // P(|n| > 2) = 0.0455 for a standard normal; the count of 40,000 has standard deviation ~41.7.
  int beyond = 0;
  const int n = 40000;
  for (int k = 0; k < n; ++k) beyond += std::abs(Noise::standard_normal(7, 0, k)) > 2.0;
  EXPECT_NEAR(beyond, 0.0455 * n, 4.5 * std::sqrt(0.0455 * 0.9545 * n));
}

TEST(Noise, EachSampleDependsOnlyOnSeedElementAndIndex) {
  const Noise a(vec({1.0, 1.0}), 0.01, 99), b(vec({1.0, 1.0}), 0.01, 99), c(vec({1.0, 1.0}), 0.01, 100);
  const std::vector<double> a0 = samples(a, 50, 0.01), b0 = samples(b, 50, 0.01), c0 = samples(c, 50, 0.01);
  EXPECT_EQ(a0, b0);  // the same seed, another block object: the same noise
  EXPECT_NE(a0, c0);
  EXPECT_NE(a0, samples(a, 50, 0.01, 1));  // the elements are separate streams
  // Asked again for sample 17, in any order, the answer is the same.
  BlockEvaluator evaluator(a);
  evaluator.set_time(0.17);
  const double first = evaluator.output(0)[0];
  evaluator.set_time(0.30);
  evaluator.output(0);
  evaluator.set_time(0.17);
  EXPECT_EQ(evaluator.output(0)[0], first);
  EXPECT_EQ(first, a0[17]);
}

TEST(Noise, NeedsASeed) {
  EXPECT_NE(load_error("rigflow: 1\nname: n\nblocks:\n  w: {type: noise, power: 1, period: 0.01}\n").find("needs a 'seed'"),
            std::string::npos);
  EXPECT_THROW(Noise(vec({-1.0}), 0.01, 1), std::invalid_argument);
  EXPECT_THROW(Noise(vec({1.0}), 0.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
