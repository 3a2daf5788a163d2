// SweepWorker (framework/sweep/sweep_runner.h): a run that changes only initial states reuses
// the compiled diagram; a run that changes other numbers rebuilds it and re-designs only what
// those numbers reach. Every result must equal, bit for bit, the result of building that run
// afresh (sweep::run_one), which is the second method here.
#include <cmath>

#include "framework/sweep/sweep_runner.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

void expect_identical(const sweep::RunResult& reused, const sweep::RunResult& fresh) {
  ASSERT_EQ(reused.ok, fresh.ok) << reused.reason << " / " << fresh.reason;
  ASSERT_EQ(reused.metrics.size(), fresh.metrics.size());
  for (size_t m = 0; m < fresh.metrics.size(); ++m) {
    if (std::isnan(fresh.metrics[m])) {
      EXPECT_TRUE(std::isnan(reused.metrics[m])) << "metric " << m;
    } else {
      EXPECT_EQ(reused.metrics[m], fresh.metrics[m]) << "metric " << m << " of run " << fresh.index;
    }
  }
}

TEST(SweepWorker, InitialStateRunsShareOneBuildAndEqualFreshBuilds) {
  const auto spec = sweep::load_sweep_file(source_path("diagrams/sweeps/tlip_region.yaml"));
  const auto runs = sweep::expand_runs(spec);
  sweep::SweepWorker worker(spec, standard_registry());
  // Every 37th run of the 21 x 21 grid: both balancing and failing states.
  int checked = 0, balanced = 0;
  for (size_t i = 0; i < runs.size(); i += 37, ++checked) {
    const sweep::RunResult reused = worker.run(runs[i]);
    expect_identical(reused, sweep::run_one(spec, runs[i], standard_registry()));
    balanced += reused.metrics[0] == 1.0;
  }
  EXPECT_EQ(worker.builds(), 1);
  EXPECT_GT(checked, 10);
  EXPECT_GT(balanced, 0);
  EXPECT_LT(balanced, checked);  // the runs differ: the reused build is not replaying one answer
}

TEST(SweepWorker, ANumberNoDesignReadsRebuildsButKeepsTheDesign) {
  const auto spec = sweep::load_sweep_file(source_path("tests/sweeps/tlip_gyro_limit.yaml"));
  const auto runs = sweep::expand_runs(spec);
  sweep::SweepWorker worker(spec, standard_registry());
  for (const auto& run : runs) expect_identical(worker.run(run), sweep::run_one(spec, run, standard_registry()));
  EXPECT_EQ(worker.builds(), 3);
  EXPECT_EQ(worker.designs_reused(), 2);  // the LQR, designed for the first run only
}

TEST(SweepWorker, ANumberADesignReadsDesignsAgain) {
  const auto spec = sweep::load_sweep_file(source_path("tests/sweeps/tlip_plant_mass.yaml"));
  const auto runs = sweep::expand_runs(spec);
  sweep::SweepWorker worker(spec, standard_registry());
  std::vector<double> peaks;
  for (const auto& run : runs) {
    const sweep::RunResult reused = worker.run(run);
    expect_identical(reused, sweep::run_one(spec, run, standard_registry()));
    peaks.push_back(reused.metrics[0]);
  }
  EXPECT_EQ(worker.builds(), 3);
  EXPECT_EQ(worker.designs_reused(), 0);
  EXPECT_NE(peaks[0], peaks[2]);  // the mass reaches the run
}

}  // namespace
}  // namespace rigflow::testing
