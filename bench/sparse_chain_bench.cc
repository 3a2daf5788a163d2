// Sparse Jacobians from the block graph (docs/sparse.md): the targets of issue 18 as ratios
// measured in this run. A plain program; it prints, and exits 1 if a target is missed.
//
// The chain: a step into N first-order lags 1/(0.05 s + 1) in series, 10 s with BDF, rtol 1e-6,
// atol 1e-9, output every 0.1 s; its diagram is written here as text and loaded like a file.
//   1. N = 1,000 and N = 10,000 under auto (sparse): growth ratio of the CPU times (medians of
//      at least 7; the wall time ratio beside it), target <= 12; then the peak
//      RSS of the process so far (before any dense run, whose N x N matrix would dominate it).
//   2. N = 3,000, sparse against dense: ratio, target <= 1/20; with the analytic Jacobian (every
//      block knows its own) and by column-grouped differences (an expression in front).
//   3. N = 300, sparse against dense: largest difference of the logged outputs (target within
//      the tolerance, here 1e3 * rtol) and the step counts (target within 10 %).
//   4. 100 copies of the pendulum loop of paper 000 (diagrams/tlip_momentum.yaml, each copy a
//      subsystem) in one diagram under auto, against 100 runs of one copy: target <= 1.3; and
//      the first copy's state against the lone run's.
// Each timing is the median of `--repeats` (default 3) interleaved runs; only the simulation
// is timed (loading and compiling are printed apart).
#include <sys/resource.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>

#include "bench/timing.h"
#include "blocks/standard_blocks.h"
#include "framework/compiled_diagram.h"
#include "framework/loader.h"
#include "framework/simulator.h"

namespace {

using rigflow::bench::median;
using rigflow::bench::time_of;

// With `limited`, a pass-through expression (out = u) between the step and the chain: it knows
// no analytic Jacobian (muParser's formula), so the sparse solver differences by column groups.
std::string chain_yaml(int n, const char* linear_solver, bool limited = false) {
  std::ostringstream yaml;
  yaml << "rigflow: 1\nname: chain\nsimulation:\n  t_end: 10\n  dt_out: 0.1\n"
       << "  solver: {method: bdf, rtol: 1e-6, atol: 1e-9, linear_solver: " << linear_solver << "}\n"
       << "blocks:\n  u: {type: step, time: 0}\n";
  for (int i = 0; i < n; ++i) yaml << "  lag" << i << ": {type: transfer_function, num: [1], den: [0.05, 1]}\n";
  if (limited) yaml << "  limit: {type: expression, inputs: [u], formula: \"u\"}\n";
  yaml << "wires:\n" << (limited ? "  - u.out -> limit.u\n  - limit.out -> lag0.in\n" : "  - u.out -> lag0.in\n");
  for (int i = 1; i < n; ++i) yaml << "  - lag" << i - 1 << ".out -> lag" << i << ".in\n";
  yaml << "log: [lag0.out, lag" << n / 2 << ".out, lag" << n - 1 << ".out]\n";
  return yaml.str();
}

// `copies` instances of the pendulum loop, each an inline subsystem without ports holding the
// blocks and wires of diagrams/tlip_momentum.yaml, with that file's simulation settings.
std::string pendulums_yaml(int copies) {
  const YAML::Node one = YAML::LoadFile(RIGFLOW_SOURCE_DIR "/diagrams/tlip_momentum.yaml");
  YAML::Node many;
  many["rigflow"] = 1;
  many["name"] = "pendulums";
  many["parameters"] = one["parameters"];
  many["simulation"] = one["simulation"];
  for (int c = 0; c < copies; ++c) {
    YAML::Node copy;
    copy["type"] = "subsystem";
    copy["parameters"] = one["parameters"];
    copy["ports"]["inputs"] = YAML::Load("[]");
    copy["ports"]["outputs"] = YAML::Load("[]");
    copy["blocks"] = one["blocks"];
    copy["wires"] = one["wires"];
    many["blocks"]["p" + std::to_string(c)] = copy;
  }
  many["wires"] = YAML::Load("[]");
  many["log"] = YAML::Load("[p0/plant.x]");
  return YAML::Dump(many);
}

std::unique_ptr<rigflow::CompiledDiagram> compile(const std::string& yaml, const std::string& name) {
  return std::make_unique<rigflow::CompiledDiagram>(
      rigflow::build_diagram(rigflow::load_diagram_text(yaml, name), rigflow::standard_registry()));
}

struct Run {
  rigflow::ResultTable table;
  rigflow::SolverStatistics stats;
  double seconds = 0, cpu_seconds = 0;
};

Run simulate(const rigflow::CompiledDiagram& compiled) {
  Run run;
  rigflow::Simulator simulator(compiled, compiled.diagram().simulation);
  const rigflow::bench::Timing timing = time_of([&] { simulator.run(run.table); });
  run.seconds = timing.wall;
  run.cpu_seconds = timing.cpu;
  run.stats = simulator.statistics();
  return run;
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // kilobytes on Linux
}

bool report(const char* what, double value, double target, bool at_most = true) {
  const bool ok = at_most ? value <= target : value >= target;
  std::printf("  %-58s %10.4g  (target %s %g: %s)\n", what, value, at_most ? "<=" : ">=", target, ok ? "ok" : "MISSED");
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--repeats") == 0) repeats = std::atoi(argv[i + 1]);
  bool all_ok = true;

  std::printf("1. chain growth under auto, N = 1,000 and 10,000 (medians of %d)\n", std::max(repeats, 7));
  double built = 0;
  std::unique_ptr<rigflow::CompiledDiagram> small, large;
  built += time_of([&] { small = compile(chain_yaml(1000, "auto"), "chain1000.yaml"); }).wall;
  const double built_large = time_of([&] { large = compile(chain_yaml(10000, "auto"), "chain10000.yaml"); }).wall;
  // The N = 1,000 run lasts a tenth of a second, so a neighbour's burst on this shared machine
  // moves its wall time most: more repeats here, and the ratio judged on CPU time (the wall
  // time ratio printed beside it).
  std::vector<double> t_small, t_large, cpu_small, cpu_large;
  Run last_small, last_large;
  for (int r = 0; r < std::max(repeats, 7); ++r) {
    last_small = simulate(*small);
    t_small.push_back(last_small.seconds);
    cpu_small.push_back(last_small.cpu_seconds);
    last_large = simulate(*large);
    t_large.push_back(last_large.seconds);
    cpu_large.push_back(last_large.cpu_seconds);
  }
  std::printf("  load + compile: N=1000 %.3f s, N=10000 %.3f s\n", built, built_large);
  std::printf("  N=1000: %.4f s wall, %.4f s cpu, %ld steps;  N=10000: %.4f s wall, %.4f s cpu, %ld steps, %s\n",
              median(t_small), median(cpu_small), last_small.stats.steps, median(t_large), median(cpu_large),
              last_large.stats.steps, last_large.stats.linear_solver.c_str());
  std::printf("  wall time ratio N=10000 / N=1000: %.3f\n", median(t_large) / median(t_small));
  all_ok &= report("cpu time(N=10000) / cpu time(N=1000)", median(cpu_large) / median(cpu_small), 12.0);
  std::printf("  peak RSS after N=10000 (no dense run yet): %.1f MB (a dense 10000^2 matrix alone: %.0f MB)\n",
              peak_rss_mb(), 10000.0 * 10000.0 * 8 / 1e6);
  large.reset();

  std::printf("2. chain N = 3,000, sparse against dense (medians of %d)\n", repeats);
  const auto sparse3000 = compile(chain_yaml(3000, "sparse"), "chain3000s.yaml");
  const auto dense3000 = compile(chain_yaml(3000, "dense"), "chain3000d.yaml");
  const auto grouped3000 = compile(chain_yaml(3000, "sparse", true), "chain3000g.yaml");
  std::vector<double> t_sparse, t_dense, t_grouped;
  Run sparse_run, dense_run, grouped_run;
  for (int r = 0; r < repeats; ++r) {
    sparse_run = simulate(*sparse3000);
    t_sparse.push_back(sparse_run.seconds);
    grouped_run = simulate(*grouped3000);
    t_grouped.push_back(grouped_run.seconds);
    dense_run = simulate(*dense3000);
    t_dense.push_back(dense_run.seconds);
  }
  std::printf("  sparse %.4f s (%ld steps, %ld Jacobians, %ld rhs for Jacobians); dense %.4f s (%ld steps, %ld "
              "Jacobians, %ld rhs for Jacobians)\n",
              median(t_sparse), sparse_run.stats.steps, sparse_run.stats.jacobian_evaluations,
              sparse_run.stats.jacobian_rhs_evaluations, median(t_dense), dense_run.stats.steps,
              dense_run.stats.jacobian_evaluations, dense_run.stats.jacobian_rhs_evaluations);
  all_ok &= report("time(sparse) / time(dense), N=3000", median(t_sparse) / median(t_dense), 1.0 / 20);
  std::printf("  sparse by column-grouped differences (an expression in front): %.4f s (%ld steps, %ld rhs for "
              "Jacobians, %s)\n",
              median(t_grouped), grouped_run.stats.steps, grouped_run.stats.jacobian_rhs_evaluations,
              grouped_run.stats.linear_solver.c_str());
  all_ok &= report("time(sparse, grouped differences) / time(dense), N=3000", median(t_grouped) / median(t_dense),
                   1.0 / 20);

  std::printf("3. chain N = 300, same answers\n");
  const Run s300 = simulate(*compile(chain_yaml(300, "sparse"), "chain300s.yaml"));
  const Run d300 = simulate(*compile(chain_yaml(300, "dense"), "chain300d.yaml"));
  double worst = 0;
  for (int r = 0; r < d300.table.rows(); ++r)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(s300.table.value(r, c) - d300.table.value(r, c)));
  std::printf("  steps: sparse %ld, dense %ld\n", s300.stats.steps, d300.stats.steps);
  all_ok &= report("largest |sparse - dense| of the logged outputs", worst, 1e3 * 1e-6);
  all_ok &= report("|steps(sparse) - steps(dense)| / steps(dense)",
                   std::abs(static_cast<double>(s300.stats.steps - d300.stats.steps)) / d300.stats.steps, 0.10);

  std::printf("4. 100 pendulum loops in one diagram (auto) against 100 runs of one (medians of %d)\n", repeats);
  const auto one = compile(pendulums_yaml(1), "pendulum1.yaml");
  const auto hundred = compile(pendulums_yaml(100), "pendulums100.yaml");
  std::vector<double> t_one, t_hundred;
  Run many_run, one_run;
  for (int r = 0; r < repeats; ++r) {
    double total = 0;
    for (int k = 0; k < 100; ++k) {
      one_run = simulate(*one);
      total += one_run.seconds;
    }
    t_one.push_back(total);
    many_run = simulate(*hundred);
    t_hundred.push_back(many_run.seconds);
  }
  std::printf("  100 separate runs %.4f s; one diagram of 100 copies %.4f s (%d states, %ld steps, %s)\n",
              median(t_one), median(t_hundred), hundred->num_states(), many_run.stats.steps,
              many_run.stats.linear_solver.c_str());
  all_ok &= report("time(100 copies) / time(100 runs)", median(t_hundred) / median(t_one), 1.3);
  // The first copy's state against the lone run's (same settings, the copies start alike).
  double apart = 0;
  for (int r = 0; r < one_run.table.rows(); ++r)
    for (int c = 0; c < 4; ++c) apart = std::max(apart, std::abs(many_run.table.value(r, c) - one_run.table.value(r, c)));
  std::printf("  one run: %ld steps, %s\n", one_run.stats.steps, one_run.stats.linear_solver.c_str());
  all_ok &= report("largest |copy 0 - lone run| of plant.x (rtol 1e-9)", apart, 1e-5);
  std::printf("%s\n", all_ok ? "all targets met" : "some targets missed");
  return all_ok ? 0 : 1;
}
