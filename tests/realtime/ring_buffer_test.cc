// The SPSC ring and the duration histogram against independent references.
#include "framework/realtime/ring_buffer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include "framework/realtime/statistics.h"

namespace rigflow::realtime {
namespace {

TEST(RecordRing, FullAndEmptyAreReported) {
  RecordRing ring(3, 2);
  EXPECT_EQ(ring.front(), nullptr);
  double record[2] = {1, 2};
  EXPECT_TRUE(ring.try_push(record));
  EXPECT_TRUE(ring.try_push(record));
  EXPECT_TRUE(ring.try_push(record));
  EXPECT_FALSE(ring.try_push(record));
  EXPECT_EQ(ring.size(), 3u);
  ASSERT_NE(ring.front(), nullptr);
  EXPECT_EQ(ring.front()[1], 2);
  ring.pop();
  EXPECT_TRUE(ring.try_push(record));
}

TEST(RecordRing, ConcurrentProducerAndConsumerLoseAndReorderNothing) {
  RecordRing ring(64, 3);
  const long count = 200000;
  std::thread producer([&] {
    for (long i = 0; i < count; ++i) {
      const double record[3] = {static_cast<double>(i), 2.0 * i, -1.0 * i};
      while (!ring.try_push(record)) std::this_thread::yield();
    }
  });
  long expected = 0;
  while (expected < count) {
    const double* record = ring.front();
    if (!record) {
      std::this_thread::yield();
      continue;
    }
    ASSERT_EQ(record[0], expected);
    ASSERT_EQ(record[1], 2.0 * expected);
    ASSERT_EQ(record[2], -1.0 * expected);
    ring.pop();
    ++expected;
  }
  producer.join();
  EXPECT_EQ(ring.front(), nullptr);
}

TEST(DurationHistogram, PercentilesMatchSortedSamples) {
  std::mt19937 generator(7);
  std::lognormal_distribution<double> distribution(9.0, 1.0);  // around 8 us, long tail
  DurationHistogram histogram;
  std::vector<std::int64_t> samples;
  for (int i = 0; i < 20000; ++i) {
    const auto value = static_cast<std::int64_t>(distribution(generator));
    samples.push_back(value);
    histogram.add(value);
  }
  std::sort(samples.begin(), samples.end());
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    // Nearest rank on the sorted samples; the histogram rounds up to its 100 ns bin edge.
    const std::int64_t exact = samples[static_cast<size_t>(std::ceil(q * samples.size())) - 1];
    EXPECT_GE(histogram.percentile(q), exact) << q;
    EXPECT_LE(histogram.percentile(q), exact + DurationHistogram::kBinNanoseconds) << q;
  }
  EXPECT_EQ(histogram.max(), samples.back());
  EXPECT_EQ(histogram.percentile(1.0), samples.back());
  histogram.add(50'000'000);  // beyond the last bin: the exact maximum
  EXPECT_EQ(histogram.percentile(1.0), 50'000'000);
}

TEST(DurationHistogram, AddAllCountsEverySampleOfTheOther) {
  DurationHistogram first, second, together;
  for (std::int64_t i = 0; i < 1000; ++i) {
    const std::int64_t a = 37 * i % 5000, b = 20'000 + 11 * i;
    first.add(a), together.add(a);
    second.add(b), together.add(b);
  }
  second.add(40'000'000), together.add(40'000'000);  // one in the overflow bin
  first.add_all(second);
  EXPECT_EQ(first.count(), together.count());
  EXPECT_EQ(first.max(), 40'000'000);
  EXPECT_DOUBLE_EQ(first.mean(), together.mean());
  for (double q : {0.1, 0.5, 0.9, 0.999, 1.0}) EXPECT_EQ(first.percentile(q), together.percentile(q)) << q;
}

}  // namespace
}  // namespace rigflow::realtime
