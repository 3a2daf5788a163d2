// Timing statistics of a real-time run, gathered without allocating: durations go into a
// fixed histogram (0.1 µs bins up to 10 ms, then one overflow bin) with the exact maximum kept
// beside it, so percentiles are exact to 0.1 µs for any run length.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rigflow::realtime {

class DurationHistogram {
 public:
  static constexpr std::int64_t kBinNanoseconds = 100;
  static constexpr std::size_t kBins = 100000;  // up to 10 ms

  DurationHistogram() : counts_(kBins + 1, 0) {}
  void add(std::int64_t nanoseconds);  // negative values count as 0
  void clear();
  void add_all(const DurationHistogram& other);  // as if every sample of `other` were added here

  std::int64_t count() const { return count_; }
  std::int64_t max() const { return max_; }
  double mean() const { return count_ > 0 ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0; }
  // The smallest bin upper edge below which a fraction `q` of the samples lies (q in [0, 1]);
  // the exact maximum if that falls in the overflow bin or above it.
  std::int64_t percentile(double q) const;

 private:
  std::vector<std::int64_t> counts_;
  std::int64_t count_ = 0, sum_ = 0, max_ = 0;
};

struct BlockTiming {
  std::string name;
  std::int64_t total_nanoseconds = 0;
  std::int64_t max_nanoseconds = 0;
  std::int64_t calls = 0;
};

struct RunStatistics {
  DurationHistogram lateness;      // wake-up time minus the deadline, per tick
  DurationHistogram compute;       // wake-up to commands sent, per tick
  DurationHistogram diagram;       // the same without the time in the rig link (sensors in, commands out)
  std::vector<BlockTiming> blocks;  // output calculation per block, plus the state advance
  std::int64_t ticks = 0;          // computed ticks
  std::int64_t overruns = 0;       // ticks that ended after the next deadline
  std::int64_t skipped_periods = 0;
  std::int64_t max_consecutive_overruns = 0;
  std::int64_t log_records_dropped = 0;  // ring buffer full
  std::int64_t log_records_written = 0;
  double preflight_worst_compute_seconds = 0.0;

  // Human-readable summary: lateness and compute percentiles, overruns, the costliest blocks.
  std::string report(double period_seconds) const;
};

}  // namespace rigflow::realtime
