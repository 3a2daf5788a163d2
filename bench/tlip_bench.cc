// rigflow against a hand-written SUNDIALS program on the pendulum of
// diagrams/tlip_momentum.yaml (nonlinear plant, saturating gyro with its zero crossings, LQR),
// 100 s simulated, CVODE BDF, rtol 1e-8 (atol as in the diagram), in the same run.
//
// rigflow: the diagram loaded and compiled once; each timed run is a Simulator over it writing
// the diagram's logged signals to a table in memory. The hand-written program
// (bench/tlip_handwritten.h) writes its own equations and records what the diagram logs
// (state, gyro output, voltage, centre-of-mass angle) at the same output times. Neither
// includes loading or the LQR design.
//
// Prints: step and right-hand-side counts side by side (target: steps within 5 %), the
// largest difference of the two trajectories, median wall and CPU times of interleaved runs
// and their ratios rigflow/handwritten (target: wall at most 1.15). Exits non-zero when the
// trajectories disagree. With --problem_json=PATH it also writes the problem (parameters,
// gain, initial state, settings and the hand-written final state) for bench/tlip_scipy.py.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "bench/timing.h"
#include "bench/tlip_problem.h"
#include "framework/simulator.h"

namespace {

constexpr double kEndTime = 100.0, kRelativeTolerance = 1e-8, kAbsoluteTolerance = 1e-11;
constexpr int kRepeats = 21;

std::string diagram_path() { return std::string(RIGFLOW_SOURCE_DIR) + "/diagrams/tlip_momentum.yaml"; }

tlip_handwritten::Setup setup() {
  return tlip_handwritten::load_setup(diagram_path(), {}, kEndTime, 0.0, kRelativeTolerance, kAbsoluteTolerance);
}

struct RigflowRun {
  rigflow::ResultTable table;
  rigflow::SolverStatistics stats;
};

RigflowRun run_rigflow(const rigflow::CompiledDiagram& compiled) {
  rigflow::Simulator simulator(compiled, compiled.diagram().simulation);
  RigflowRun run;
  simulator.run(run.table);
  run.stats = simulator.statistics();
  return run;
}

using rigflow::bench::median;
using rigflow::bench::time_of;
using rigflow::bench::Timing;

// Largest |difference| of the logged signals over the common output grid (inf if the grids
// or the columns differ).
double largest_difference(const RigflowRun& a, const tlip_handwritten::Trajectory& b) {
  if (a.table.rows() != static_cast<int>(b.times.size())) return INFINITY;
  const char* labels[7] = {"plant.x[0]",  "plant.x[1]",      "plant.x[2]",
                           "plant.x[3]",  "gyro.out[0]",     "controller.u[0]",
                           "plant.center_of_mass_angle[0]"};
  double worst = 0;
  for (int i = 0; i < 7; ++i) {
    const int column = a.table.column(labels[i]);
    if (column < 0) return INFINITY;
    for (int r = 0; r < a.table.rows(); ++r) {
      if (std::abs(a.table.times()[r] - b.times[r]) > 1e-9) return INFINITY;
      worst = std::max(worst, std::abs(a.table.value(r, column) - b.rows[r][i]));
    }
  }
  return worst;
}

void write_problem(const std::string& path, const tlip_handwritten::Problem& p, const tlip_handwritten::Trajectory& t,
                   double rigflow_wall, double rigflow_cpu) {
  FILE* out = std::fopen(path.c_str(), "w");
  if (!out) throw std::runtime_error("cannot write " + path);
  const tlip_handwritten::Physical& q = p.p;
  std::fprintf(out,
               "{\"m1\": %.17g, \"m2\": %.17g, \"m3\": %.17g, \"m4\": %.17g, \"l1\": %.17g, \"l2\": %.17g,\n"
               " \"J1\": %.17g, \"J2\": %.17g, \"J3\": %.17g, \"J4\": %.17g, \"Jm\": %.17g, \"B\": %.17g,\n"
               " \"Kt\": %.17g, \"Kb\": %.17g, \"R\": %.17g, \"g\": %.17g,\n",
               q.m1, q.m2, q.m3, q.m4, q.l1, q.l2, q.J1, q.J2, q.J3, q.J4, q.Jm, q.B, q.Kt, q.Kb, q.R, q.g);
  std::fprintf(out, " \"gyro_range\": %.17g, \"theta2_trim\": %.17g,\n", p.gyro_range, p.theta2_trim);
  std::fprintf(out, " \"K\": [%.17g, %.17g, %.17g, %.17g], \"x0\": [%.17g, %.17g, %.17g, %.17g],\n", p.K[0], p.K[1],
               p.K[2], p.K[3], p.x0[0], p.x0[1], p.x0[2], p.x0[3]);
  std::fprintf(out, " \"t_end\": %.17g, \"dt_out\": %.17g, \"rtol\": %.17g, \"atol\": %.17g,\n", p.t_end, p.dt_out,
               p.rtol, p.atol);
  const auto& last = t.rows.back();
  std::fprintf(out, " \"handwritten_final\": [%.17g, %.17g, %.17g, %.17g], \"handwritten_steps\": %ld,\n", last[0],
               last[1], last[2], last[3], t.steps);
  std::fprintf(out, " \"rigflow_wall_s\": %.17g, \"rigflow_cpu_s\": %.17g}\n", rigflow_wall, rigflow_cpu);
  std::fclose(out);
}

// Returns false if the two programs disagree.
bool compare(const std::string& problem_json) {
  const tlip_handwritten::Setup s = setup();
  RigflowRun ours;
  tlip_handwritten::Trajectory theirs;
  std::vector<double> ours_wall, theirs_wall, ours_cpu, theirs_cpu;
  for (int repeat = 0; repeat < kRepeats; ++repeat) {  // interleaved, so drifts in load hit both
    const Timing a = time_of([&] { ours = run_rigflow(*s.compiled); });
    const Timing b = time_of([&] { theirs = tlip_handwritten::simulate(s.problem); });
    ours_wall.push_back(a.wall), ours_cpu.push_back(a.cpu);
    theirs_wall.push_back(b.wall), theirs_cpu.push_back(b.cpu);
  }
  const double difference = largest_difference(ours, theirs);
  std::printf("tlip_momentum.yaml, %g s, BDF, rtol %g, atol %g, output every %g s\n", kEndTime, kRelativeTolerance,
              kAbsoluteTolerance, s.problem.dt_out);
  std::printf("steps: rigflow %ld, handwritten %ld (%+.2f %%, target within 5 %%)\n", ours.stats.steps, theirs.steps,
              100.0 * (static_cast<double>(ours.stats.steps) / static_cast<double>(theirs.steps) - 1));
  std::printf("rhs evaluations: rigflow %ld, handwritten %ld\n", ours.stats.rhs_evaluations, theirs.rhs_evaluations);
  std::printf("events: rigflow %ld, handwritten %ld\n", ours.stats.events, theirs.events);
  std::printf("largest difference of the logged signals over %d rows: %.2e\n", ours.table.rows(), difference);
  const double wall_a = median(ours_wall), wall_b = median(theirs_wall);
  const double cpu_a = median(ours_cpu), cpu_b = median(theirs_cpu);
  std::printf("wall time (median of %d): rigflow %.3f ms, handwritten %.3f ms\n", kRepeats, 1e3 * wall_a, 1e3 * wall_b);
  std::printf("cpu time (median of %d): rigflow %.3f ms, handwritten %.3f ms\n", kRepeats, 1e3 * cpu_a, 1e3 * cpu_b);
  std::printf("ratio rigflow/handwritten: %.3f wall, %.3f cpu (target <= 1.15)\n", wall_a / wall_b, cpu_a / cpu_b);
  if (!problem_json.empty()) write_problem(problem_json, s.problem, theirs, wall_a, cpu_a);
  return difference < 1e-5;  // rtol 1e-8 on states of order 0.1-1; u = K x with |K| ~ 500
}

void BM_Rigflow(benchmark::State& state) {
  const tlip_handwritten::Setup s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(run_rigflow(*s.compiled).stats.steps);
}
BENCHMARK(BM_Rigflow)->Unit(benchmark::kMillisecond);

void BM_Handwritten(benchmark::State& state) {
  const tlip_handwritten::Setup s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(tlip_handwritten::simulate(s.problem).steps);
}
BENCHMARK(BM_Handwritten)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  std::string problem_json;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const char* flag = "--problem_json=";
    if (std::strncmp(argv[i], flag, std::strlen(flag)) == 0) problem_json = argv[i] + std::strlen(flag);
    else argv[kept++] = argv[i];
  }
  argc = kept;
  const bool agree = compare(problem_json);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return agree ? 0 : 1;
}
