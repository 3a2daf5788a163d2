// diagrams/two_rate_controller.yaml against its exact sampled-data solution, computed here
// independently: between consecutive hits the plant input is constant, so the plant state is
// propagated exactly by the closed-form matrix exponential of A = [0 1; 0 -a]. Also checks that
// both discrete rates fire exactly at offset + k*period and that the simulator counts the hits.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// The diagram's parameters, forced to these values so the reference below cannot drift from it.
constexpr double kA = 2.0, kB = 2.0, kReference = 1.0, kKp = 4.0, kKd = 1.0;
constexpr double kSensorPeriod = 0.01, kControlPeriod = 0.05, kEnd = 3.0;
// Both rates are whole multiples of this grid (2 and 10 steps): the output spacing.
constexpr double kGrid = 0.005;
constexpr int kSensorSteps = 2, kControlSteps = 10;
// The controller's offset in grid steps: 5 (0.025 s, the diagram's value) puts its hits between
// the sensor's; 4 (0.02 s) makes every controller hit coincide with a sensor hit.
int control_offset_steps = 5;
double control_offset() { return control_offset_steps * kGrid; }

LoadOptions parameter_overrides() {
  LoadOptions options;
  auto set = [&](const std::string& name, double value) {
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", value);
    options.overrides[name] = text;
  };
  set("a", kA), set("b", kB), set("reference", kReference), set("kp", kKp), set("kd", kKd);
  set("sensor_period", kSensorPeriod), set("control_period", kControlPeriod), set("control_offset", control_offset());
  return options;
}

bool sensor_hit(int step) { return step % kSensorSteps == 0; }
bool control_hit(int step) {
  return step >= control_offset_steps && (step - control_offset_steps) % kControlSteps == 0;
}

struct Sample {
  double position, velocity, sensor, control;
};

// The exact solution at every grid time, values after that instant's hits (as the simulator logs).
// At an instant where both rates hit, the sensor samples first and the controller reads the new
// sample: the controller depends on the sensor through direct feedthrough.
std::vector<Sample> exact_solution() {
  // x(t + h) = Phi(h) x(t) + Gamma(h) u for constant u over [t, t + h]:
  //   Phi = [1, (1 - e^-ah)/a; 0, e^-ah],  Gamma = b [(h - (1 - e^-ah)/a)/a; (1 - e^-ah)/a].
  const double h = kGrid, decay = std::exp(-kA * h), rise = (1.0 - decay) / kA;
  const double phi01 = rise, phi11 = decay;
  const double gamma0 = kB * (h - rise) / kA, gamma1 = kB * rise;
  double position = 0.0, velocity = 0.0, sensor = 0.0, control = 0.0;
  double previous_error = kReference;  // the controller's x0
  const int steps = static_cast<int>(std::lround(kEnd / kGrid));
  std::vector<Sample> samples;
  for (int step = 0; step <= steps; ++step) {
    if (sensor_hit(step)) sensor = position;
    if (control_hit(step)) {
      const double error = kReference - sensor;
      control = kKp * error + kKd * (error - previous_error) / kControlPeriod;
      previous_error = error;
    }
    samples.push_back({position, velocity, sensor, control});
    const double next_position = position + phi01 * velocity + gamma0 * control;
    velocity = phi11 * velocity + gamma1 * control;
    position = next_position;
  }
  return samples;
}

struct SimulatedRun {
  ResultTable table;
  SolverStatistics statistics;
};

SimulatedRun simulate_diagram() {
  auto compiled = compile_file(source_path("diagrams/two_rate_controller.yaml"), parameter_overrides());
  const SimulationSpec& spec = compiled->diagram().simulation;
  EXPECT_EQ(spec.solver.rtol, 1e-9);
  EXPECT_EQ(spec.t_end, kEnd);
  EXPECT_EQ(spec.dt_out, kGrid);
  Simulator simulator(*compiled, spec);
  SimulatedRun run;
  simulator.run(run.table);
  run.statistics = simulator.statistics();
  return run;
}

// max |simulated - exact| / max |exact| over the run.
double relative_error(const std::vector<double>& simulated, const std::vector<double>& exact) {
  double worst = 0.0, scale = 0.0;
  for (size_t i = 0; i < exact.size(); ++i) {
    worst = std::max(worst, std::abs(simulated[i] - exact[i]));
    scale = std::max(scale, std::abs(exact[i]));
  }
  return worst / scale;
}

TEST(TwoRateController, MatchesTheExactSampledDataSolution) {
  const SimulatedRun run = simulate_diagram();
  const std::vector<Sample> exact = exact_solution();
  ASSERT_EQ(run.table.rows(), static_cast<int>(exact.size()));
  std::vector<double> position, velocity, sensor, control;
  for (const Sample& s : exact) {
    position.push_back(s.position), velocity.push_back(s.velocity);
    sensor.push_back(s.sensor), control.push_back(s.control);
  }
  for (int r = 0; r < run.table.rows(); ++r) ASSERT_NEAR(run.table.times()[r], r * kGrid, 1e-12);
  const double errors[] = {relative_error(run.table.series("plant.out[0]"), position),
                           relative_error(run.table.series("plant.out[1]"), velocity),
                           relative_error(run.table.series("sensor.out[0]"), sensor),
                           relative_error(run.table.series("controller.out[0]"), control)};
  for (double error : errors) EXPECT_LT(error, 1e-6);
  std::printf("two_rate_controller relative errors: position %.3g, velocity %.3g, sensor %.3g, control %.3g\n",
              errors[0], errors[1], errors[2], errors[3]);
  // The loop does settle on the set-point (a sanity check of the reference itself).
  EXPECT_NEAR(exact.back().position, kReference, 1e-2);
}

// A held signal may change only at its own hits, and must change at each hit where the exact
// solution changes; `hit` says which grid steps are hits.
void expect_changes_only_at_hits(const std::vector<double>& simulated, const std::vector<double>& exact,
                                 bool (*hit)(int), const std::string& name) {
  int changes = 0;
  for (size_t step = 1; step < simulated.size(); ++step) {
    const bool changed = simulated[step] != simulated[step - 1];
    const bool should_change = exact[step] != exact[step - 1];
    if (!hit(static_cast<int>(step))) {
      EXPECT_FALSE(changed) << name << " changed between hits at t = " << step * kGrid;
    } else if (should_change) {
      EXPECT_TRUE(changed) << name << " did not change at its hit t = " << step * kGrid;
    }
    changes += changed;
  }
  EXPECT_GT(changes, 50) << name;  // the check above saw real changes, not a constant signal
}

TEST(TwoRateController, DiscreteBlocksFireExactlyAtOffsetPlusMultiplesOfThePeriod) {
  const SimulatedRun run = simulate_diagram();
  const std::vector<Sample> exact = exact_solution();
  std::vector<double> sensor, control;
  for (const Sample& s : exact) sensor.push_back(s.sensor), control.push_back(s.control);
  expect_changes_only_at_hits(run.table.series("sensor.out[0]"), sensor, sensor_hit, "sensor");
  expect_changes_only_at_hits(run.table.series("controller.out[0]"), control, control_hit, "controller");
  // The controller's output is 0 until its first hit at control_offset, and jumps there.
  const auto u = run.table.series("controller.out[0]");
  for (int step = 0; step < control_offset_steps; ++step) EXPECT_EQ(u[step], 0.0);
  EXPECT_NEAR(u[control_offset_steps], kKp * kReference, 1e-12);  // e = 1, no derivative kick
}

TEST(TwoRateController, SolverStatisticsCountEverySampleInstant) {
  const SimulatedRun run = simulate_diagram();
  // Sample instants in [0, t_end]: the sensor's 0, 0.01, ..., 3 and the controller's
  // 0.025, 0.075, ..., 2.975; they never coincide, so the instants are the sum of both.
  const long sensor_hits = std::lround(kEnd / kSensorPeriod) + 1;
  const long control_hits = static_cast<long>(std::floor((kEnd - control_offset()) / kControlPeriod)) + 1;
  EXPECT_EQ(sensor_hits, 301);
  EXPECT_EQ(control_hits, 60);
  EXPECT_EQ(run.statistics.sample_hits, sensor_hits + control_hits);
  EXPECT_EQ(run.statistics.events, 0);
  std::printf("two_rate_controller statistics: %ld sample hits, %ld steps, %ld rhs evaluations, %ld reinitialisations\n",
              run.statistics.sample_hits, run.statistics.steps, run.statistics.rhs_evaluations,
              run.statistics.reinitialisations);
}

TEST(TwoRateController, CoincidentHitsSampleBeforeTheControllerReads) {
  // With control_offset = 0.02 s every controller hit is also a sensor hit: the simulator must
  // compute the sensor's new sample before the controller uses it, count each shared instant
  // once, and still match the exact solution (which samples first, see exact_solution).
  control_offset_steps = 4;
  const SimulatedRun run = simulate_diagram();
  const std::vector<Sample> exact = exact_solution();
  control_offset_steps = 5;
  ASSERT_EQ(run.table.rows(), static_cast<int>(exact.size()));
  std::vector<double> position, control;
  for (const Sample& s : exact) position.push_back(s.position), control.push_back(s.control);
  EXPECT_LT(relative_error(run.table.series("plant.out[0]"), position), 1e-6);
  EXPECT_LT(relative_error(run.table.series("controller.out[0]"), control), 1e-6);
  EXPECT_EQ(run.statistics.sample_hits, 301);  // 0, 0.01, ..., 3: the controller adds no instant
}

}  // namespace
}  // namespace rigflow::testing
