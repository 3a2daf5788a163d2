// The cost of the evaluation path, and of compiling, as the diagram grows.
//
// The diagram is a ring of N gain -> integrator pairs (2N blocks, N states), assembled in C++:
//   integrator_i.out -> gain_(i+1).in,  gain_i.out -> integrator_i.in,  the last feeds gain_0.
// BM_Derivatives times CompiledDiagram::calc_derivatives (every output, then every derivative)
// and reports ns_per_block = CPU time per evaluation / 2N; a flat figure across N means linear cost.
// BM_Compile times Diagram::validate + the CompiledDiagram constructor (the blocks are built
// outside the timed region) and BM_BuildAndCompile the whole assembly.
#include <benchmark/benchmark.h>

#include <ctime>
#include <string>

#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "framework/compiled_diagram.h"

namespace {

using rigflow::CompiledDiagram;
using rigflow::Diagram;

// Adds the 2N blocks without connecting them.
void add_blocks(Diagram& diagram, int pairs) {
  for (int i = 0; i < pairs; ++i) {
    // Gains in (-1, 0) keep the ring stable, so the states stay finite however long it runs.
    auto gain = std::make_unique<rigflow::Gain>(Eigen::MatrixXd::Constant(1, 1, -0.5 - 0.4 * (i % 2)));
    gain->set_name("gain_" + std::to_string(i));
    diagram.add_block(std::move(gain));
    auto integrator = std::make_unique<rigflow::Integrator>(Eigen::VectorXd::Constant(1, 1.0 + 0.001 * i));
    integrator->set_name("integrator_" + std::to_string(i));
    diagram.add_block(std::move(integrator));
  }
}

void connect_ring(Diagram& diagram, int pairs) {
  for (int i = 0; i < pairs; ++i) {
    const std::string index = std::to_string(i), next = std::to_string((i + 1) % pairs);
    diagram.connect("gain_" + index, "out", "integrator_" + index, "in");
    diagram.connect("integrator_" + index, "out", "gain_" + next, "in");
  }
}

double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

Diagram ring(int pairs) {
  Diagram diagram;
  add_blocks(diagram, pairs);
  connect_ring(diagram, pairs);
  diagram.validate();
  return diagram;
}

void BM_Derivatives(benchmark::State& state) {
  const int pairs = static_cast<int>(state.range(0));
  const CompiledDiagram compiled(ring(pairs));
  rigflow::Workspace ws = compiled.make_workspace();
  double t = 0.0;
  // Thread CPU time, not wall time: on a shared machine the wall clock also counts the time other
  // processes had the core.
  const double start = thread_cpu_seconds();
  for (auto _ : state) {
    compiled.calc_derivatives(ws, t);
    benchmark::DoNotOptimize(ws.derivatives.data());
    benchmark::ClobberMemory();
    t += 1e-6;
  }
  const double elapsed = thread_cpu_seconds() - start;
  const double blocks = 2.0 * pairs;
  state.counters["blocks"] = blocks;
  state.counters["ns_per_block"] = 1e9 * elapsed / (static_cast<double>(state.iterations()) * blocks);
}
BENCHMARK(BM_Derivatives)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000);

void BM_Compile(benchmark::State& state) {
  const int pairs = static_cast<int>(state.range(0));
  for (auto _ : state) {
    state.PauseTiming();
    Diagram diagram;
    add_blocks(diagram, pairs);
    state.ResumeTiming();
    connect_ring(diagram, pairs);
    diagram.validate();
    CompiledDiagram compiled(std::move(diagram));
    benchmark::DoNotOptimize(compiled.num_states());
  }
  state.counters["blocks"] = 2.0 * pairs;
}
BENCHMARK(BM_Compile)->Arg(10000)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_BuildAndCompile(benchmark::State& state) {
  const int pairs = static_cast<int>(state.range(0));
  for (auto _ : state) {
    CompiledDiagram compiled(ring(pairs));
    benchmark::DoNotOptimize(compiled.num_states());
  }
  state.counters["blocks"] = 2.0 * pairs;
}
BENCHMARK(BM_BuildAndCompile)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
