// Sparse Jacobians from the block graph (docs/sparse.md): the targets of issue 18 as ratios
// measured in this run. A plain program; it prints, and exits 1 if a target is missed.
//
// The chain: a step into N first-order lags 1/(0.05 s + 1) in series, 10 s with BDF, rtol 1e-6,
// atol 1e-9, output every 0.1 s; its diagram is written here as text and loaded like a file.
//   1. N = 1,000 and N = 10,000 under auto (sparse): growth ratio, target <= 12; then the peak
//      RSS of the process so far (before any dense run, whose N x N matrix would dominate it).
//   2. N = 3,000, sparse against dense: ratio, target <= 1/20.
//   3. N = 300, sparse against dense: largest difference of the logged outputs (target within
//      the tolerance, here 1e3 * rtol) and the step counts (target within 10 %).
//   4. 100 copies of the pendulum loop of paper 000 (diagrams/tlip_momentum.yaml, each copy a
//      subsystem) in one diagram under auto, against 100 runs of one copy: target <= 1.3; and
//      the first copy's state against the lone run's.
// Each timing is the median of `--repeats` (default 3) interleaved runs; only the simulation
// is timed (loading and compiling are printed apart).
#include <sys/resource.h>

#include <yaml-cpp/yaml.h>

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

std::string chain_yaml(int n, const char* linear_solver) {
  std::ostringstream yaml;
  yaml << "rigflow: 1\nname: chain\nsimulation:\n  t_end: 10\n  dt_out: 0.1\n"
       << "  solver: {method: bdf, rtol: 1e-6, atol: 1e-9, linear_solver: " << linear_solver << "}\n"
       << "blocks:\n  u: {type: step, time: 0}\n";
  for (int i = 0; i < n; ++i) yaml << "  lag" << i << ": {type: transfer_function, num: [1], den: [0.05, 1]}\n";
  yaml << "wires:\n  - u.out -> lag0.in\n";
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
  double seconds = 0;
};

Run simulate(const rigflow::CompiledDiagram& compiled) {
  Run run;
  rigflow::Simulator simulator(compiled, compiled.diagram().simulation);
  run.seconds = time_of([&] { simulator.run(run.table); }).wall;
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
  std::printf("  %-58s %10.4f  (target %s %g: %s)\n", what, value, at_most ? "<=" : ">=", target, ok ? "ok" : "MISSED");
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--repeats") == 0) repeats = std::atoi(argv[i + 1]);
  bool all_ok = true;

  std::printf("1. chain growth under auto, N = 1,000 and 10,000 (medians of %d)\n", repeats);
  double built = 0;
  std::unique_ptr<rigflow::CompiledDiagram> small, large;
  built += time_of([&] { small = compile(chain_yaml(1000, "auto"), "chain1000.yaml"); }).wall;
  const double built_large = time_of([&] { large = compile(chain_yaml(10000, "auto"), "chain10000.yaml"); }).wall;
  std::vector<double> t_small, t_large;
  Run last_large;
  for (int r = 0; r < repeats; ++r) {
    t_small.push_back(simulate(*small).seconds);
    last_large = simulate(*large);
    t_large.push_back(last_large.seconds);
  }
  std::printf("  load + compile: N=1000 %.3f s, N=10000 %.3f s\n", built, built_large);
  std::printf("  N=1000: %.4f s;  N=10000: %.4f s, %ld steps, %s\n", median(t_small), median(t_large),
              last_large.stats.steps, last_large.stats.linear_solver.c_str());
  all_ok &= report("time(N=10000) / time(N=1000)", median(t_large) / median(t_small), 12.0);
  std::printf("  peak RSS after N=10000 (no dense run yet): %.1f MB (a dense 10000^2 matrix alone: %.0f MB)\n",
              peak_rss_mb(), 10000.0 * 10000.0 * 8 / 1e6);
  large.reset();

  std::printf("2. chain N = 3,000, sparse against dense (medians of %d)\n", repeats);
  const auto sparse3000 = compile(chain_yaml(3000, "sparse"), "chain3000s.yaml");
  const auto dense3000 = compile(chain_yaml(3000, "dense"), "chain3000d.yaml");
  std::vector<double> t_sparse, t_dense;
  Run sparse_run, dense_run;
  for (int r = 0; r < repeats; ++r) {
    sparse_run = simulate(*sparse3000);
    t_sparse.push_back(sparse_run.seconds);
    dense_run = simulate(*dense3000);
    t_dense.push_back(dense_run.seconds);
  }
  std::printf("  sparse %.4f s (%ld steps, %ld Jacobians, %ld rhs for Jacobians); dense %.4f s (%ld steps, %ld "
              "Jacobians, %ld rhs for Jacobians)\n",
              median(t_sparse), sparse_run.stats.steps, sparse_run.stats.jacobian_evaluations,
              sparse_run.stats.jacobian_rhs_evaluations, median(t_dense), dense_run.stats.steps,
              dense_run.stats.jacobian_evaluations, dense_run.stats.jacobian_rhs_evaluations);
  all_ok &= report("time(sparse) / time(dense), N=3000", median(t_sparse) / median(t_dense), 1.0 / 20);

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
