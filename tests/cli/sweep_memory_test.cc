// Peak resident memory of `rigflow sweep` does not grow with the number of runs: a sweep of
// 2,000 runs peaks within a few MiB of one of 200 (bench/sweep_scaling.sh measures 1,000 vs
// 10,000 on the pendulum). The first-order lag keeps each run cheap; takes a few seconds.
#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/sanitizers.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// Largest resident set of any child process this test has waited for so far, in KiB.
long children_max_rss_kib() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return usage.ru_maxrss;
}

void write_sweep(const std::string& path, int samples) {
  std::ofstream out(path);
  out << "rigflow_sweep: 1\n"
      << "diagram: " << source_path("diagrams/first_order_lag.yaml") << "\n"
      << "t_end: 1 s\ndesign: random\nsamples: " << samples << "\nseed: 3\n"
      << "variables:\n  tau: {uniform: {low: 0.2, high: 0.8}}\n"
      << "set:\n  tau: tau\n"
      << "metrics:\n  y_final: {final: \"y.out[0]\"}\n  y_peak: {max_abs: y.out}\n";
}

TEST(SweepMemory, PeakResidentMemoryDoesNotGrowWithTheNumberOfRuns) {
#if RIGFLOW_UNDER_ASAN
  // AddressSanitizer holds freed memory back (a 256 MiB quarantine) to catch use after free,
  // which would read as growth: the children reuse it at once instead.
  const char* given = std::getenv("ASAN_OPTIONS");
  const std::string options = std::string(given ? given : "") + ":quarantine_size_mb=0";
  setenv("ASAN_OPTIONS", options.c_str(), 1);
#endif
  const std::string dir = std::filesystem::temp_directory_path() / ("rigflow_sweep_memory_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_sweep(dir + "/small.yaml", 200);
  write_sweep(dir + "/large.yaml", 2000);
  const auto small = run_rigflow("sweep " + dir + "/small.yaml --out " + dir + "/small.csv");
  ASSERT_EQ(small.exit_code, 0) << small.err;
  const long small_kib = children_max_rss_kib();  // the small sweep is the largest child so far
  const auto large = run_rigflow("sweep " + dir + "/large.yaml --out " + dir + "/large.csv");
  ASSERT_EQ(large.exit_code, 0) << large.err;
  EXPECT_NE(large.out.find("2000 runs"), std::string::npos) << large.out;
  const long large_kib = children_max_rss_kib();  // max(small, large)
  EXPECT_GT(small_kib, 1000);  // a real measurement (rigflow is far bigger than 1 MiB)
  EXPECT_LT(large_kib - small_kib, 3 * 1024) << "200 runs: " << small_kib << " KiB, 2000 runs: " << large_kib << " KiB";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rigflow::testing
