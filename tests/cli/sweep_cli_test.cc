// `rigflow sweep` from the command line, threaded and under `mpirun --oversubscribe -np 3`:
// the two result files must be byte-identical.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/sanitizers.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {


TEST(SweepCommand, ThreadedAndMpiResultsAreIdentical) {
  const std::string dir = std::filesystem::temp_directory_path() / ("rigflow_sweep_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string sweep = source_path("tests/sweeps/lag_tau.yaml");
  const auto threaded = run_rigflow("sweep " + sweep + " --threads 2 --out " + dir + "/threaded.csv");
  ASSERT_EQ(threaded.exit_code, 0) << threaded.err;
  EXPECT_NE(threaded.out.find("20 runs"), std::string::npos) << threaded.out;
  // Both report the sweep's own time (bench/sweep_scaling.sh reads it).
  EXPECT_NE(threaded.out.find("sweep: 20 runs in "), std::string::npos) << threaded.out;
  // Under the sanitizers LeakSanitizer would report OpenMPI's own allocations, most of them from
  // plugins it has unloaded by then (no names to suppress them by): leak checking is off for
  // the ranks, and on for everything else the suite runs.
#if RIGFLOW_UNDER_ASAN
  const std::string no_leak_check = "ASAN_OPTIONS=detect_leaks=0 ";
#else
  const std::string no_leak_check;
#endif
  const std::string mpi = no_leak_check + "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
                          "mpirun --oversubscribe -np 3 " + std::string(RIGFLOW_BINARY) + " sweep " + sweep +
                          " --out " + dir + "/mpi.csv > " + dir + "/mpi.log 2>&1";
  ASSERT_EQ(std::system(mpi.c_str()), 0) << file_text(dir + "/mpi.log");
  EXPECT_NE(file_text(dir + "/mpi.log").find("on 3 MPI ranks"), std::string::npos) << file_text(dir + "/mpi.log");
  EXPECT_NE(file_text(dir + "/mpi.log").find("sweep: 20 runs in "), std::string::npos) << file_text(dir + "/mpi.log");
  const std::string a = file_text(dir + "/threaded.csv"), b = file_text(dir + "/mpi.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  std::filesystem::remove_all(dir);
}

TEST(SweepCommand, BadSweepFileExitsWithOne) {
  const auto result = run_rigflow("sweep " + source_path("diagrams/first_order_lag.yaml"));
  EXPECT_EQ(result.exit_code, 1);
  // (Line 2: line 1 is the editor's schema comment.)
  EXPECT_NE(result.err.find("first_order_lag.yaml:2:1: error: unknown key 'rigflow' in sweep"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace rigflow::testing
