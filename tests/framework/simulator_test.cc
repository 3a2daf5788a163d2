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
    spec.solver.method = "rk4";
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
