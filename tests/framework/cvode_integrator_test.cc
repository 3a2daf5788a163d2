// The CVODE integrator's step bound (docs/yaml.md, max_step): unlimited without zero crossings,
// dt_out with them unless max_step is given, and a given max_step used as it is.
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// x = 1 + 0.1 t, exactly linear, so CVODE's error estimate lets its steps grow freely; `abs`
// adds a zero crossing (|x| at x = 0) that never fires. 100 s, one output a second.
std::string ramp(bool with_crossing, const std::string& solver) {
  return std::string("rigflow: 1\nblocks:\n  c: {type: constant, value: 0.1}\n  x: {type: integrator, x0: 1}\n") +
         (with_crossing ? "  a: {type: abs}\nwires: [c.out -> x.in, x.out -> a.in]\n" : "wires: [c.out -> x.in]\n") +
         "log: [x.out]\nsimulation: {t_end: 100, dt_out: 1, solver: {" + solver + "}}\n";
}

// The number of CVODE steps a run takes; every output row is checked against x = 1 + 0.1 t.
long steps_of(const std::string& yaml) {
  auto compiled = compile_text(yaml);
  Simulator simulator(*compiled, compiled->diagram().simulation);
  ResultTable table;
  simulator.run(table);
  EXPECT_EQ(table.rows(), 101);
  for (int r = 0; r < table.rows(); ++r) EXPECT_NEAR(table.value(r, 0), 1 + 0.1 * table.times()[r], 1e-9);
  return simulator.statistics().steps;
}

TEST(CvodeIntegrator, StepsAreUnlimitedWithoutZeroCrossings) {
  for (const std::string method : {"bdf", "adams"}) {
    const long steps = steps_of(ramp(false, "method: " + method));
    // Fewer steps than outputs: the steps pass output times, which are interpolated.
    EXPECT_LT(steps, 100) << method;
  }
}

TEST(CvodeIntegrator, ZeroCrossingsBoundTheStepsByDtOut) {
  for (const std::string method : {"bdf", "adams"}) {
    const long steps = steps_of(ramp(true, "method: " + method));
    EXPECT_GE(steps, 100) << method;  // 100 s in steps of at most dt_out = 1 s
  }
}

TEST(CvodeIntegrator, AGivenMaxStepIsUsedAsItIsEvenWithZeroCrossings) {
  const long wide = steps_of(ramp(true, "method: bdf, max_step: 50"));
  EXPECT_LT(wide, 100);
  const long narrow = steps_of(ramp(false, "method: bdf, max_step: 0.25"));
  EXPECT_GE(narrow, 400);  // 100 s in steps of at most 0.25 s
}

}  // namespace
}  // namespace rigflow::testing
