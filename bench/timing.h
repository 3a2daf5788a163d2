// Timing helpers shared by the benchmarks that race rigflow against a hand-written program:
// wall and CPU time of one call, and the median of interleaved repeats.
#pragma once

#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

namespace rigflow::bench {

struct Timing {
  double wall = 0, cpu = 0;  // seconds
};

template <typename Function>
Timing time_of(Function&& function) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  function();
  const std::clock_t cpu_end = std::clock();
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
          static_cast<double>(cpu_end - cpu_start) / CLOCKS_PER_SEC};
}

inline double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

}  // namespace rigflow::bench
