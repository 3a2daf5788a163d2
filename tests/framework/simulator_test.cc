// The CVODE simulator against analytic solutions.
#include <cmath>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

TEST(Simulator, FirstOrderLagMatchesAnalyticStepResponse) {
  auto compiled = compile_file(source_path("diagrams/first_order_lag.yaml"));
  ResultTable table = simulate(*compiled);
  const auto y = table.series("y.out[0]");
  ASSERT_GT(table.rows(), 100);
  const double tau = 0.5, t_step = 0.1;
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    const double exact = t < t_step ? 0.0 : 1.0 - std::exp(-(t - t_step) / tau);
    // relative error against the step height
    EXPECT_NEAR(y[r], exact, 1e-6) << "at t = " << t;
  }
}

TEST(Simulator, FixedStepRk4ConvergesAtFourthOrder) {
  auto run = [](double h) {
    LoadOptions options;
    options.overrides["t_step"] = "0";
    auto compiled = compile_file(source_path("diagrams/first_order_lag.yaml"), options);
    SimulationSpec spec = compiled->diagram().simulation;
    spec.solver.method = SolverMethod::kRk4;
    spec.solver.step = h;
    spec.dt_out = 0.5;
    Simulator simulator(*compiled, spec);
    ResultTable table;
    simulator.run(table);
    const double t = table.times().back();
    return std::abs(table.series("y.out[0]").back() - (1.0 - std::exp(-t / 0.5)));
  };
  const double coarse = run(0.02), fine = run(0.01);
  EXPECT_GT(coarse / fine, 14.0);  // 2^4 = 16 for a fourth-order method
  EXPECT_LT(coarse / fine, 18.0);
}

}  // namespace
}  // namespace rigflow::testing

namespace rigflow::testing {
namespace {

// Adams (fixed-point iteration) and BDF (Newton) on the harmonic oscillator against cos t.
TEST(Simulator, AdamsAndBdfBothMatchTheOscillatorsClosedForm) {
  const std::string diagram = R"(
rigflow: 1
blocks:
  x: {type: integrator, x0: 1}
  v: {type: integrator, x0: 0}
  k: {type: gain, k: -1}
wires: [v.out -> x.in, x.out -> k.in, k.out -> v.in]
log: [x.out]
simulation: {t_end: 10, dt_out: 0.1, solver: {method: adams, rtol: 1e-10, atol: 1e-12}}
)";
  for (const SolverMethod solver : {SolverMethod::kAdams, SolverMethod::kBdf}) {
    const std::string method = solver_method_name(solver);
    auto compiled = compile_text(diagram);
    SimulationSpec spec = compiled->diagram().simulation;
    spec.solver.method = solver;
    Simulator simulator(*compiled, spec);
    ResultTable table;
    simulator.run(table);
    ASSERT_EQ(table.rows(), 101) << method;
    for (int r = 0; r < table.rows(); ++r)
      EXPECT_NEAR(table.value(r, 0), std::cos(table.times()[r]), 1e-7) << method << " at t = " << table.times()[r];
    EXPECT_GT(simulator.statistics().steps, 0) << method;
    EXPECT_EQ(simulator.statistics().jacobian_evaluations > 0, solver == SolverMethod::kBdf) << method;
  }
}

}  // namespace
}  // namespace rigflow::testing
