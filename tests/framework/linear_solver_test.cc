// simulation.solver.linear_solver: how it is read (placed errors), what auto chooses, and that
// every solver gives the same answers: on a chain of first-order lags against its closed form,
// and on every diagram in diagrams/ against the dense solver.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "framework/jacobian_pattern.h"
#include "framework/linear_solver.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace linear_solver_test {

// With `limited`, a pass-through expression (out = u) between the step and the chain: a block
// without an analytic Jacobian, so the sparse solver differences by column groups.
std::string chain_yaml(int n, const std::string& linear_solver, bool limited = false) {
  std::ostringstream yaml;
  yaml << "rigflow: 1\nname: chain\nsimulation:\n  t_end: 10\n  dt_out: 0.1\n  solver: {method: bdf, rtol: 1e-6, "
          "atol: 1e-9, linear_solver: "
       << linear_solver << "}\nblocks:\n  u: {type: step, time: 0}\n";
  for (int i = 0; i < n; ++i) yaml << "  lag" << i << ": {type: transfer_function, num: [1], den: [0.05, 1]}\n";
  if (limited) yaml << "  limit: {type: expression, inputs: [u], formula: \"u\"}\n";
  yaml << "wires:\n" << (limited ? "  - u.out -> limit.u\n  - limit.out -> lag0.in\n" : "  - u.out -> lag0.in\n");
  for (int i = 1; i < n; ++i) yaml << "  - lag" << i - 1 << ".out -> lag" << i << ".in\n";
  yaml << "log: [lag0.out, lag9.out, lag99.out, lag199.out, lag" << n - 1 << ".out]\n";
  return yaml.str();
}

// Stage k (1-based) of a chain of identical lags tau after a unit step at 0: the Erlang
// distribution function, 1 - exp(-s) * sum_{i<k} s^i / i!, with s = t / tau (terms in logs).
double chain_stage(int k, double t, double tau) {
  const double s = t / tau;
  if (s == 0) return 0.0;
  double sum = 0.0;
  for (int i = 0; i < k; ++i) sum += std::exp(-s + i * std::log(s) - std::lgamma(i + 1.0));
  return 1.0 - sum;
}

struct ChainRun {
  ResultTable table;
  SolverStatistics stats;
};

ChainRun run_chain(int n, const std::string& linear_solver, bool limited = false) {
  std::unique_ptr<CompiledDiagram> compiled = compile_text(chain_yaml(n, linear_solver, limited), "chain.yaml");
  Simulator simulator(*compiled, compiled->diagram().simulation);
  ChainRun run;
  simulator.run(run.table);
  run.stats = simulator.statistics();
  return run;
}

TEST(LinearSolverSetting, UnknownNameIsAPlacedError) {
  const std::string error = load_error(
      "rigflow: 1\nname: x\nsimulation:\n  solver:\n    linear_solver: sprase\nblocks: {}\nwires: []\n", "x.yaml");
  EXPECT_NE(error.find("x.yaml:5:20: error: unknown linear_solver 'sprase'"), std::string::npos) << error;
  EXPECT_NE(error.find("sparse"), std::string::npos) << error;
}

TEST(LinearSolverSetting, NonBdfMethodRefusesALinearSolver) {
  const std::string error = load_error(
      "rigflow: 1\nname: x\nsimulation:\n  solver: {method: adams, linear_solver: dense}\nblocks: {}\nwires: []\n",
      "x.yaml");
  EXPECT_NE(error.find("x.yaml:4:"), std::string::npos) << error;
  EXPECT_NE(error.find("linear_solver applies to method bdf only"), std::string::npos) << error;
}

// The build's RIGFLOW_WITH_KLU decides which of the next two runs; the other is skipped. The
// build configured with -DRIGFLOW_WITH_KLU=OFF runs the first (docs/sparse.md, "Without KLU").
TEST(LinearSolverSetting, SparseWithoutKluIsAPlacedError) {
  if (klu_available()) GTEST_SKIP() << "this build has KLU (RIGFLOW_WITH_KLU=ON)";
  const std::string yaml = "rigflow: 1\nname: x\nsimulation:\n  solver:\n    linear_solver: sparse\nblocks: {}\nwires: []\n";
  const std::string error = load_error(yaml, "x.yaml");
  EXPECT_NE(error.find("x.yaml:5:20: error: linear_solver: sparse needs SUNDIALS' KLU solver"), std::string::npos)
      << error;
  // auto still runs there, on banded or dense LU.
  const ChainRun chain = run_chain(300, "auto");
  EXPECT_NE(chain.stats.linear_solver.find("this build has no KLU"), std::string::npos) << chain.stats.linear_solver;
}

TEST(LinearSolverSetting, SparseWithKluIsAcceptedAndRuns) {
  if (!klu_available()) GTEST_SKIP() << "this build has no KLU (RIGFLOW_WITH_KLU=OFF)";
  const std::string yaml = "rigflow: 1\nname: x\nsimulation:\n  solver:\n    linear_solver: sparse\nblocks: {}\nwires: []\n";
  EXPECT_EQ(load_error(yaml, "x.yaml"), "");
  const ChainRun chain = run_chain(300, "sparse");
  EXPECT_EQ(chain.stats.linear_solver.rfind("sparse: asked for", 0), 0u) << chain.stats.linear_solver;
}

TEST(LinearSolverChoice, AutoDecidesOnSizeAndDensity) {
  EXPECT_EQ(choose_linear_solver(LinearSolverKind::kAuto, 4, nullptr).kind, LinearSolverKind::kDense);
  std::vector<std::vector<int>> chain(3000), full(200);
  for (int i = 0; i < 3000; ++i) chain[i] = i == 0 ? std::vector<int>{0} : std::vector<int>{i - 1, i};
  for (auto& row : full)
    for (int j = 0; j < 200; ++j) row.push_back(j);
  const JacobianPattern sparse = pattern_from_rows(3000, chain), dense = pattern_from_rows(200, full);
  const LinearSolverChoice big = choose_linear_solver(LinearSolverKind::kAuto, 3000, &sparse);
  EXPECT_EQ(big.kind, klu_available() ? LinearSolverKind::kSparse : LinearSolverKind::kBanded) << big.reason;
  EXPECT_NE(big.reason.find("3000 states"), std::string::npos) << big.reason;
  EXPECT_EQ(choose_linear_solver(LinearSolverKind::kAuto, 200, &dense).kind, LinearSolverKind::kDense);
  EXPECT_EQ(choose_linear_solver(LinearSolverKind::kKrylov, 3000, &sparse).kind, LinearSolverKind::kKrylov);
}

// N = 300: every linear solver follows the closed form within the tolerance's reach, and the
// sparse one takes the dense one's steps within 10 %.
TEST(LinearSolverAnswers, ChainOf300LagsMatchesTheClosedFormUnderEverySolver) {
  std::vector<std::string> solvers = {"dense", "banded", "krylov", "auto", "auto limited"};
  if (klu_available()) solvers.insert(solvers.end(), {"sparse", "sparse limited"});
  const ChainRun dense = run_chain(300, "dense");
  const int stages[] = {1, 10, 100, 200, 300};
  for (const std::string& solver : solvers) {
    SCOPED_TRACE(solver);
    const bool limited = solver.find(" limited") != std::string::npos;
    const ChainRun run = solver == "dense" ? dense : run_chain(300, solver.substr(0, solver.find(' ')), limited);
    double worst = 0.0;
    for (int r = 0; r < run.table.rows(); ++r)
      for (int c = 0; c < 5; ++c)
        worst = std::max(worst, std::abs(run.table.value(r, c) - chain_stage(stages[c], run.table.times()[r], 0.05)));
    EXPECT_LT(worst, 1e-4);
    EXPECT_NEAR(static_cast<double>(run.stats.steps), static_cast<double>(dense.stats.steps), 0.1 * dense.stats.steps);
  }
  if (klu_available()) {
    // Every block of the plain chain knows its Jacobian; the expression does not.
    const ChainRun sparse = run_chain(300, "sparse"), grouped = run_chain(300, "sparse", true);
    EXPECT_NE(sparse.stats.linear_solver.find(", analytic Jacobian"), std::string::npos)
        << sparse.stats.linear_solver;
    EXPECT_EQ(sparse.stats.jacobian_column_groups, 0);
    EXPECT_EQ(sparse.stats.jacobian_rhs_evaluations, 0);
    EXPECT_EQ(sparse.stats.jacobian_nonzeros, 300 + 299);
    EXPECT_NE(grouped.stats.linear_solver.find("finite differences in 2 column groups"), std::string::npos)
        << grouped.stats.linear_solver;
    EXPECT_EQ(grouped.stats.jacobian_rhs_evaluations, 2 * grouped.stats.jacobian_evaluations);
    const ChainRun automatic = run_chain(300, "auto");
    EXPECT_NE(automatic.stats.linear_solver.find("auto: 300 states"), std::string::npos) << automatic.stats.linear_solver;
  }
}

std::vector<std::string> variable_step_diagrams() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("diagrams"))) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string text = file_text(entry.path().string());
    if (text.find("rigflow_rig: 1") == std::string::npos && text.find("rigflow_sweep: 1") == std::string::npos)
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

ResultTable run_with(const std::string& path, LinearSolverKind kind, double tighten = 1.0) {
  std::unique_ptr<CompiledDiagram> compiled = compile_file_with_hwio(path);
  SimulationSpec settings = compiled->diagram().simulation;
  settings.solver.linear_solver = kind;
  settings.solver.rtol /= tighten;
  settings.solver.atol /= tighten;
  Simulator simulator(*compiled, settings);
  ResultTable table;
  simulator.run(table);
  return table;
}

// Under auto every diagram here gives what the dense solver (the only one before) gives, and
// the sparse solver agrees with it to the solver's tolerance. What "to the tolerance" allows is
// measured, not assumed: the closed loops with estimators and quantised sensors amplify any
// change of the steps, and the dense solver's own answer on tlip_estimated moves by up to 8e-3
// when rtol is divided by 10 (docs/sparse.md). Each column may differ by 3 times that
// move, or by 1000 rtol times its size, whichever is larger.
TEST(LinearSolverAnswers, EveryDiagramGivesTheSameResultsUnderAutoAndSparse) {
  int compared = 0;
  for (const std::string& path : variable_step_diagrams()) {
    SCOPED_TRACE(path);
    std::unique_ptr<CompiledDiagram> probe = compile_file_with_hwio(path);
    const SolverSpec& solver = probe->diagram().simulation.solver;
    if (solver.method != SolverMethod::kBdf) continue;
    const ResultTable dense = run_with(path, LinearSolverKind::kDense);
    const ResultTable tight = run_with(path, LinearSolverKind::kDense, 10.0);
    std::vector<LinearSolverKind> others = {LinearSolverKind::kAuto};
    if (klu_available()) others.push_back(LinearSolverKind::kSparse);
    for (LinearSolverKind kind : others) {
      SCOPED_TRACE(linear_solver_name(kind));
      const ResultTable other = run_with(path, kind);
      ASSERT_EQ(other.rows(), dense.rows());
      for (size_t c = 0; c < dense.labels().size(); ++c) {
        const int k = static_cast<int>(c);
        double size = 0.0, worst = 0.0, spread = 0.0;
        for (int r = 0; r < dense.rows(); ++r) {
          size = std::max(size, std::abs(dense.value(r, k)));
          worst = std::max(worst, std::abs(other.value(r, k) - dense.value(r, k)));
          if (tight.rows() == dense.rows()) spread = std::max(spread, std::abs(tight.value(r, k) - dense.value(r, k)));
        }
        EXPECT_LE(worst, std::max(3.0 * spread, 1000.0 * solver.rtol * (1.0 + size))) << dense.labels()[c];
        if (kind == LinearSolverKind::kAuto) {
          EXPECT_EQ(worst, 0.0) << dense.labels()[c] << ": auto took dense here";
        }
      }
    }
    ++compared;
  }
  EXPECT_GE(compared, 10);
}

}  // namespace linear_solver_test
}  // namespace rigflow::testing

namespace rigflow::testing {
namespace linear_solver_test {

// `rigflow run --stats` says which linear solver ran and why.
TEST(LinearSolverStats, RunStatsNameTheChoiceAndItsReason) {
  const std::string out = "/tmp/rigflow_linear_solver_stats.csv";
  const CommandResult result =
      run_rigflow("run --stats --out " + out + " " + source_path("diagrams/first_order_lag.yaml"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("linear solver:        auto: 1 states (fewer than 100): dense"), std::string::npos)
      << result.out;
  std::remove(out.c_str());
}

}  // namespace linear_solver_test
}  // namespace rigflow::testing
