#include "framework/realtime/statistics.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace rigflow::realtime {

void DurationHistogram::add(std::int64_t nanoseconds) {
  if (nanoseconds < 0) nanoseconds = 0;
  const std::size_t bin = std::min<std::size_t>(static_cast<std::size_t>(nanoseconds / kBinNanoseconds), kBins);
  ++counts_[bin];
  ++count_;
  sum_ += nanoseconds;
  max_ = std::max(max_, nanoseconds);
}

void DurationHistogram::add_all(const DurationHistogram& other) {
  for (std::size_t bin = 0; bin < counts_.size(); ++bin) counts_[bin] += other.counts_[bin];
  count_ += other.count_;
  sum_ += other.sum_;
  max_ = std::max(max_, other.max_);
}

void DurationHistogram::clear() {
  std::fill(counts_.begin(), counts_.end(), 0);
  count_ = sum_ = max_ = 0;
}

std::int64_t DurationHistogram::percentile(double q) const {
  if (count_ == 0) return 0;
  // Rank of the sample wanted (1-based), as in the nearest-rank definition.
  const auto rank = static_cast<std::int64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::int64_t seen = 0;
  for (std::size_t bin = 0; bin < kBins; ++bin) {
    seen += counts_[bin];
    if (seen >= std::max<std::int64_t>(rank, 1))
      return std::min(max_, static_cast<std::int64_t>(bin + 1) * kBinNanoseconds);
  }
  return max_;
}

namespace {
std::string microseconds(std::int64_t nanoseconds) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << static_cast<double>(nanoseconds) / 1000.0 << " us";
  return out.str();
}
}  // namespace

std::string RunStatistics::report(double period_seconds) const {
  std::ostringstream out;
  out << "ticks " << ticks << " at " << std::setprecision(6) << 1.0 / period_seconds << " Hz, overruns " << overruns
      << " (longest run " << max_consecutive_overruns << "), skipped periods " << skipped_periods << "\n";
  out << "wake-up lateness: p50 " << microseconds(lateness.percentile(0.5)) << ", p99 "
      << microseconds(lateness.percentile(0.99)) << ", p99.9 " << microseconds(lateness.percentile(0.999))
      << ", max " << microseconds(lateness.max()) << "\n";
  out << "compute per tick: mean " << microseconds(static_cast<std::int64_t>(compute.mean())) << ", p99 "
      << microseconds(compute.percentile(0.99)) << ", max " << microseconds(compute.max())
      << " (pre-flight worst " << microseconds(static_cast<std::int64_t>(preflight_worst_compute_seconds * 1e9))
      << ")\n";
  out << "  of which the diagram (without the rig link's I/O): mean "
      << microseconds(static_cast<std::int64_t>(diagram.mean())) << ", p99 " << microseconds(diagram.percentile(0.99))
      << ", max " << microseconds(diagram.max()) << "\n";
  out << "log: " << log_records_written << " records written, " << log_records_dropped
      << " dropped (ring buffer full)\n";
  std::vector<const BlockTiming*> sorted;
  for (const auto& block : blocks) sorted.push_back(&block);
  std::sort(sorted.begin(), sorted.end(),
            [](const BlockTiming* a, const BlockTiming* b) { return a->total_nanoseconds > b->total_nanoseconds; });
  const bool timed = std::any_of(blocks.begin(), blocks.end(), [](const BlockTiming& b) { return b.calls > 0; });
  out << "time per block (mean per call, max):" << (timed ? "" : " not measured (--no-block-timing)") << "\n";
  for (const BlockTiming* block : sorted) {
    if (block->calls == 0) continue;
    out << "  " << std::left << std::setw(28) << block->name << std::right << " "
        << microseconds(block->total_nanoseconds / block->calls) << ", " << microseconds(block->max_nanoseconds)
        << "\n";
  }
  return out.str();
}

}  // namespace rigflow::realtime
