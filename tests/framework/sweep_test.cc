// Sweeps: designs, metrics against closed forms, threads giving the same file, resuming.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "framework/sweep/sweep_runner.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {


std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rigflow_sweep_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(Sweep, GridRunsMatchTheLagClosedForm) {
  const auto spec = sweep::load_sweep_file(source_path("tests/sweeps/lag_tau.yaml"));
  const auto runs = sweep::expand_runs(spec);
  ASSERT_EQ(runs.size(), 20u);  // 10 x 2, the last variable fastest
  EXPECT_DOUBLE_EQ(runs[1].values[1], -2.0);
  for (const auto& run : runs) {
    const auto result = sweep::run_one(spec, run, standard_registry());
    ASSERT_TRUE(result.ok) << result.reason;
    const double tau = run.values[0], height = run.values[1];
    const double exact = height * (1.0 - std::exp(-(1.0 - 0.1) / tau));  // step at 0.1 s
    EXPECT_NEAR(result.metrics[0], exact, 1e-7) << "tau " << tau;
    EXPECT_NEAR(result.metrics[1], std::abs(exact), 1e-7);  // monotone: the peak is the end
    const bool settled = std::abs(height * std::exp(-(0.9 - 0.1) / tau)) <= 0.05 * 1.0;
    EXPECT_EQ(result.metrics[2], settled ? 1.0 : 0.0) << "tau " << tau;
    EXPECT_EQ(result.metrics[3], 1.0);  // the step is the one event
  }
}

TEST(Sweep, LatinHypercubeUsesEveryStratumOnce) {
  const auto spec = sweep::load_sweep_file(source_path("tests/sweeps/lag_random.yaml"));
  const auto runs = sweep::expand_runs(spec);
  ASSERT_EQ(runs.size(), 20u);
  std::vector<int> strata(20, 0);
  for (const auto& run : runs) {
    const double u = (run.values[0] - 0.2) / 0.6;
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ++strata[static_cast<int>(u * 20)];
  }
  for (int count : strata) EXPECT_EQ(count, 1);
  // The same seed gives the same design.
  const auto again = sweep::expand_runs(spec);
  for (size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].values, again[i].values);
}

TEST(Sweep, ThreadsProduceTheSameFileAsOneThread) {
  const auto spec = sweep::load_sweep_file(source_path("tests/sweeps/lag_tau.yaml"));
  sweep::SweepOptions one, two;
  one.out = temp_path("one.csv");
  two.out = temp_path("two.csv");
  two.threads = 2;
  const auto a = sweep::run_sweep(spec, standard_registry(), one);
  const auto b = sweep::run_sweep(spec, standard_registry(), two);
  EXPECT_EQ(a.finished, 20);
  EXPECT_EQ(b.finished, 20);
  EXPECT_EQ(file_text(one.out), file_text(two.out));
  EXPECT_NE(file_text(one.out).find("# diagram_hash: fnv1a64:"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(one.out + ".partial"));
  std::filesystem::remove(one.out);
  std::filesystem::remove(two.out);
}

TEST(Sweep, ResumeKeepsJournalledRunsAndFinishesTheRest) {
  const auto spec = sweep::load_sweep_file(source_path("tests/sweeps/lag_tau.yaml"));
  const auto runs = sweep::expand_runs(spec);
  sweep::SweepOptions full;
  full.out = temp_path("full.csv");
  sweep::run_sweep(spec, standard_registry(), full);
  // An interrupted sweep: a journal with five finished runs and a line cut in half.
  sweep::SweepOptions resumed;
  resumed.out = temp_path("resumed.csv");
  resumed.resume = true;
  {
    std::ofstream journal(resumed.out + ".partial");
    for (int i : {3, 0, 7, 12, 19})
      journal << sweep::format_row(runs[i], sweep::run_one(spec, runs[i], standard_registry())) << "\n";
    journal << "4,0.4";  // cut short
  }
  const auto summary = sweep::run_sweep(spec, standard_registry(), resumed);
  EXPECT_EQ(summary.skipped, 5);
  EXPECT_EQ(summary.finished, 15);
  EXPECT_EQ(file_text(full.out), file_text(resumed.out));
  std::filesystem::remove(full.out);
  std::filesystem::remove(resumed.out);
}

TEST(Sweep, StopFlagInterruptsAndKeepsFinishedRuns) {
  const auto spec = sweep::load_sweep_file(source_path("tests/sweeps/lag_tau.yaml"));
  std::atomic<bool> stop{false};
  sweep::SweepOptions options;
  options.out = temp_path("stopped.csv");
  options.stop = &stop;
  options.progress = [&](long done, long) { if (done >= 4) stop = true; };
  const auto summary = sweep::run_sweep(spec, standard_registry(), options);
  EXPECT_TRUE(summary.interrupted);
  EXPECT_EQ(sweep::read_journal(options.out + ".partial").size(), static_cast<size_t>(summary.finished));
  EXPECT_FALSE(std::filesystem::exists(options.out));
  std::filesystem::remove(options.out + ".partial");
}

TEST(Sweep, BadSweepFilesArePlaced) {
  const std::string path = temp_path("bad.yaml");
  std::ofstream(path) << "rigflow_sweep: 1\ndiagram: " << source_path("diagrams/first_order_lag.yaml")
                      << "\nvariables:\n  tau: {gird: {from: 0, to: 1, count: 3}}\nmetrics:\n  m: {final: \"y.out[0]\"}\n";
  try {
    sweep::load_sweep_file(path);
    FAIL() << "expected an error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find(":4:9: error: unknown variable kind 'gird' (did you mean 'grid'?)"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

// The provenance names the solver settings every run used: values typed here in the diagram,
// read back from the results file's "# simulation:" and "# solver:" lines.
TEST(Sweep, ProvenanceRecordsTheSolverSettings) {
  const std::string diagram = temp_path("provenance_lag.yaml");
  const std::string sweep_file = temp_path("provenance.yaml");
  std::ofstream(diagram) << "rigflow: 1\nname: lag\nparameters: {tau: 0.5}\nblocks:\n"
                            "  u: {type: constant, value: 1}\n  error: {type: sum, signs: \"+-\"}\n"
                            "  rate: {type: gain, k: 1/tau}\n  y: {type: integrator, x0: 0}\n"
                            "wires: [u.out -> error.in0, y.out -> error.in1, error.out -> rate.in, rate.out -> y.in]\n"
                            "simulation:\n  t_end: 5 s\n  dt_out: 0.05 s\n"
                            "  solver: {method: adams, rtol: 1e-7, atol: 3e-10, max_step: 0.02, initial_step: 1e-5,"
                            " max_steps: 20000}\n";
  std::ofstream(sweep_file) << "rigflow_sweep: 1\ndiagram: " << std::filesystem::path(diagram).filename().string()
                            << "\nt_end: 0.5 s\nvariables:\n  tau: {list: [0.1, 0.2]}\nset:\n  tau: tau\n"
                               "metrics:\n  y_final: {final: \"y.out[0]\"}\n";
  const auto spec = sweep::load_sweep_file(sweep_file);
  sweep::SweepOptions options;
  options.out = temp_path("provenance.csv");
  ASSERT_EQ(sweep::run_sweep(spec, standard_registry(), options).finished, 2);
  // key=value pairs of the line starting with `prefix`.
  auto fields = [&](const std::string& prefix) {
    std::istringstream file(file_text(options.out));
    std::map<std::string, std::string> found;
    for (std::string line; std::getline(file, line);) {
      if (line.rfind(prefix, 0) != 0) continue;
      std::istringstream words(line.substr(prefix.size()));
      for (std::string word; words >> word;) found[word.substr(0, word.find('='))] = word.substr(word.find('=') + 1);
    }
    return found;
  };
  auto solver = fields("# solver:");
  EXPECT_EQ(solver["method"], "adams");
  EXPECT_EQ(std::stod(solver["rtol"]), 1e-7);
  EXPECT_EQ(std::stod(solver["atol"]), 3e-10);
  EXPECT_EQ(std::stod(solver["max_step"]), 0.02);
  EXPECT_EQ(std::stod(solver["initial_step"]), 1e-5);
  EXPECT_EQ(solver["max_steps"], "20000");
  EXPECT_EQ(solver["rtol"], "1e-07");  // the shortest exact text
  auto simulation = fields("# simulation:");
  EXPECT_EQ(std::stod(simulation["t_end"]), 0.5);  // the sweep's t_end, not the diagram's 5 s
  EXPECT_EQ(simulation["t_end"], "0.5");
  EXPECT_EQ(std::stod(simulation["dt_out"]), 0.05);
  for (const auto& path : {diagram, sweep_file, options.out}) std::filesystem::remove(path);
}

}  // namespace
}  // namespace rigflow::testing
