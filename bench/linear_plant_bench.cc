// rigflow against a hand-written SUNDIALS program, on the same system, in the same run.
//
// The plant: two unit masses on springs (wall -k1- m1 -k2- m2, k1 = k2 = 1, light damping
// c = 0.02 on each mass), force u on m1; state x = [p1, v1, p2, v2]:
//   dx/dt = A x + B u,  u = -K x  with K = [0.1, 0.12, 0.05, 0.06]
// (the closed-loop eigenvalues are printed and checked to be stable at start-up).
// Both programs integrate 100 s with CVODE BDF, dense linear solver with difference-quotient
// Jacobian, rtol 1e-8, atol 1e-10, and record x every 0.1 s. rigflow runs the diagram
// integrator -> gain(A), gain(-K) -> gain(B) -> sum -> integrator built in C++ from standard
// blocks. Both trajectories are checked at every output time against expm((A - B K) t) x0
// (Eigen's matrix exponential), an independent reference. The gain is mild on purpose, so the
// state is still of order 0.1 at 100 s and the comparison means something.
//
// Prints: both wall and CPU times (medians of interleaved runs), the ratios rigflow/handwritten
// (target at most 1.2), both step counts. Then the Google Benchmark table of the same two runs.
// On a loaded machine the wall time of the longer run suffers more from preemption, so the CPU
// time ratio is printed beside the wall time ratio.
#include <benchmark/benchmark.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "bench/timing.h"
#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "blocks/math/sum.h"
#include "framework/compiled_diagram.h"
#include "framework/simulator.h"

namespace {

constexpr double kEndTime = 100.0, kOutputStep = 0.1, kRelativeTolerance = 1e-8, kAbsoluteTolerance = 1e-10;

struct Plant {
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
  Eigen::RowVector4d K;
  Eigen::Vector4d x0;
};

Plant plant() {
  Plant p;
  const double k1 = 1.0, k2 = 1.0, c = 0.02;
  p.A << 0, 1, 0, 0,            //
      -(k1 + k2), -c, k2, 0,    //
      0, 0, 0, 1,               //
      k2, 0, -k2, -c;
  p.B << 0, 1, 0, 0;
  p.K << 0.1, 0.12, 0.05, 0.06;
  p.x0 << 1.0, 0.0, -0.5, 0.0;
  return p;
}

struct RunResult {
  std::vector<double> rows;  // x at every output time, 4 values a row
  long steps = 0;
  long rhs_evaluations = 0;
};

// ---------- rigflow ----------

std::unique_ptr<rigflow::CompiledDiagram> rigflow_diagram(const Plant& p) {
  rigflow::Diagram diagram;
  auto add = [&diagram](std::unique_ptr<rigflow::Block> block, const char* name) {
    block->set_name(name);
    diagram.add_block(std::move(block));
  };
  add(std::make_unique<rigflow::Integrator>(p.x0), "x");
  add(std::make_unique<rigflow::Gain>(p.A), "plant_A");
  add(std::make_unique<rigflow::Gain>(-Eigen::MatrixXd(p.K)), "feedback");
  add(std::make_unique<rigflow::Gain>(Eigen::MatrixXd(p.B)), "plant_B");
  add(std::make_unique<rigflow::Sum>("++"), "rate");
  diagram.connect("x", "out", "plant_A", "in");
  diagram.connect("x", "out", "feedback", "in");
  diagram.connect("feedback", "out", "plant_B", "in");
  diagram.connect("plant_A", "out", "rate", "in0");
  diagram.connect("plant_B", "out", "rate", "in1");
  diagram.connect("rate", "out", "x", "in");
  diagram.log("x", "out");
  diagram.simulation.t_end = kEndTime;
  diagram.simulation.dt_out = kOutputStep;
  diagram.simulation.solver.method = rigflow::SolverMethod::kBdf;
  diagram.simulation.solver.rtol = kRelativeTolerance;
  diagram.simulation.solver.atol = kAbsoluteTolerance;
  diagram.validate();
  return std::make_unique<rigflow::CompiledDiagram>(std::move(diagram));
}

RunResult run_rigflow(const rigflow::CompiledDiagram& compiled) {
  rigflow::Simulator simulator(compiled, compiled.diagram().simulation);
  rigflow::ResultTable table;
  simulator.run(table);
  RunResult result;
  result.rows.reserve(4 * table.rows());
  for (int r = 0; r < table.rows(); ++r)
    for (int i = 0; i < 4; ++i) result.rows.push_back(table.value(r, i));
  result.steps = simulator.statistics().steps;
  result.rhs_evaluations = simulator.statistics().rhs_evaluations;
  return result;
}

// ---------- the hand-written program: plain SUNDIALS C API ----------

struct HandwrittenData {
  double A[4][4];
  double B[4];
  double K[4];
};

int handwritten_rhs(realtype, N_Vector y, N_Vector ydot, void* user) {
  const auto* d = static_cast<const HandwrittenData*>(user);
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  double u = 0.0;
  for (int j = 0; j < 4; ++j) u -= d->K[j] * x[j];
  for (int i = 0; i < 4; ++i) {
    double sum = d->B[i] * u;
    for (int j = 0; j < 4; ++j) sum += d->A[i][j] * x[j];
    dx[i] = sum;
  }
  return 0;
}

RunResult run_handwritten(const Plant& p) {
  HandwrittenData data;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) data.A[i][j] = p.A(i, j);
    data.B[i] = p.B[i];
    data.K[i] = p.K[i];
  }
  SUNContext context;
  if (SUNContext_Create(nullptr, &context) != 0) std::abort();
  N_Vector y = N_VNew_Serial(4, context);
  for (int i = 0; i < 4; ++i) NV_Ith_S(y, i) = p.x0[i];
  void* memory = CVodeCreate(CV_BDF, context);
  SUNMatrix matrix = SUNDenseMatrix(4, 4, context);
  SUNLinearSolver linear = SUNLinSol_Dense(y, matrix, context);
  if (CVodeInit(memory, handwritten_rhs, 0.0, y) < 0 || CVodeSetUserData(memory, &data) < 0 ||
      CVodeSStolerances(memory, kRelativeTolerance, kAbsoluteTolerance) < 0 ||
      CVodeSetLinearSolver(memory, linear, matrix) < 0)
    std::abort();
  RunResult result;
  std::vector<double>& rows = result.rows;  // the same output grid as rigflow's, kept in memory
  rows.reserve(4 * 1001);
  for (int i = 0; i < 4; ++i) rows.push_back(NV_Ith_S(y, i));
  double t = 0.0;
  for (long k = 1; t < kEndTime - 1e-9; ++k) {
    const double t_out = std::min(k * kOutputStep, kEndTime);
    if (CVode(memory, t_out, y, &t, CV_NORMAL) < 0) std::abort();
    for (int i = 0; i < 4; ++i) rows.push_back(NV_Ith_S(y, i));
  }
  CVodeGetNumSteps(memory, &result.steps);
  CVodeGetNumRhsEvals(memory, &result.rhs_evaluations);
  CVodeFree(&memory);
  SUNLinSolFree(linear);
  SUNMatDestroy(matrix);
  N_VDestroy(y);
  SUNContext_Free(&context);
  return result;
}

// ---------- comparison ----------

using rigflow::bench::median;
using rigflow::bench::time_of;
using rigflow::bench::Timing;

// Largest deviation from expm(closed_loop t) x0 over the output grid.
double trajectory_error(const RunResult& result, const Eigen::Matrix4d& closed_loop, const Eigen::Vector4d& x0) {
  double worst = 0;
  const int rows = static_cast<int>(result.rows.size() / 4);
  for (int r = 0; r < rows; ++r) {
    const Eigen::Vector4d exact = (closed_loop * (r * kOutputStep)).exp() * x0;
    for (int i = 0; i < 4; ++i) worst = std::max(worst, std::abs(result.rows[4 * r + i] - exact[i]));
  }
  return worst;
}

// Returns false if either program is wrong (the benchmark then exits non-zero).
bool compare() {
  const Plant p = plant();
  const Eigen::Matrix4d closed_loop = p.A - p.B * p.K;
  const Eigen::Vector4cd eigenvalues = closed_loop.eigenvalues();
  std::printf("closed-loop eigenvalues:");
  bool stable = true;
  for (int i = 0; i < 4; ++i) {
    std::printf(" %.4f%+.4fi", eigenvalues[i].real(), eigenvalues[i].imag());
    stable = stable && eigenvalues[i].real() < 0;
  }
  std::printf("%s\n", stable ? "  (stable)" : "  (UNSTABLE)");

  const auto compiled = rigflow_diagram(p);
  RunResult rigflow_result, handwritten_result;
  std::vector<double> rigflow_wall, handwritten_wall, rigflow_cpu, handwritten_cpu;
  for (int repeat = 0; repeat < 31; ++repeat) {  // interleaved, so drifts in machine load hit both
    const Timing a = time_of([&] { rigflow_result = run_rigflow(*compiled); });
    const Timing b = time_of([&] { handwritten_result = run_handwritten(p); });
    rigflow_wall.push_back(a.wall), rigflow_cpu.push_back(a.cpu);
    handwritten_wall.push_back(b.wall), handwritten_cpu.push_back(b.cpu);
  }
  const double rigflow_error = trajectory_error(rigflow_result, closed_loop, p.x0);
  const double handwritten_error = trajectory_error(handwritten_result, closed_loop, p.x0);
  const Eigen::Vector4d final_state = (closed_loop * kEndTime).exp() * p.x0;
  std::printf("trajectory error vs expm (max over %zu rows): rigflow %.2e, handwritten %.2e (|x(100)| = %.3f)\n",
              rigflow_result.rows.size() / 4, rigflow_error, handwritten_error, final_state.cwiseAbs().maxCoeff());
  std::printf("output rows: rigflow %zu, handwritten %zu\n", rigflow_result.rows.size() / 4,
              handwritten_result.rows.size() / 4);
  std::printf("steps: rigflow %ld, handwritten %ld\n", rigflow_result.steps, handwritten_result.steps);
  std::printf("rhs evaluations: rigflow %ld, handwritten %ld\n", rigflow_result.rhs_evaluations,
              handwritten_result.rhs_evaluations);
  const double wall_a = median(rigflow_wall), wall_b = median(handwritten_wall);
  const double cpu_a = median(rigflow_cpu), cpu_b = median(handwritten_cpu);
  std::printf("wall time (median of 31): rigflow %.3f ms, handwritten %.3f ms\n", 1e3 * wall_a, 1e3 * wall_b);
  std::printf("cpu time (median of 31): rigflow %.3f ms, handwritten %.3f ms\n", 1e3 * cpu_a, 1e3 * cpu_b);
  std::printf("ratio rigflow/handwritten: %.3f wall, %.3f cpu (target <= 1.2)\n", wall_a / wall_b, cpu_a / cpu_b);
  const double tolerance = 1e-5;  // both should be far below this at rtol 1e-8
  return stable && rigflow_error < tolerance && handwritten_error < tolerance &&
         rigflow_result.rows.size() == handwritten_result.rows.size();
}

void BM_Rigflow(benchmark::State& state) {
  const auto compiled = rigflow_diagram(plant());
  for (auto _ : state) benchmark::DoNotOptimize(run_rigflow(*compiled).steps);
}
BENCHMARK(BM_Rigflow)->Unit(benchmark::kMillisecond);

void BM_Handwritten(benchmark::State& state) {
  const Plant p = plant();
  for (auto _ : state) benchmark::DoNotOptimize(run_handwritten(p).steps);
}
BENCHMARK(BM_Handwritten)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  const bool correct = compare();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return correct ? 0 : 1;
}
