// rigflow run --metrics: a simulated second-order step response against its closed form
// (y = 1 - exp(-zeta wn t)(cos wd t + zeta/sqrt(1 - zeta^2) sin wd t): overshoot
// exp(-pi zeta/sqrt(1 - zeta^2)), peak time pi/wd; rise and settling times solved on the closed
// form by bisection here), and the errors for a bad signal.
#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <regex>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace run_metrics_test {

using std::numbers::pi;

double metric(const std::string& json, const std::string& key) {
  const std::regex pattern("\"" + key + R"(": ([-+0-9.eE]+|null))");
  std::smatch match;
  if (!std::regex_search(json, match, pattern)) {
    ADD_FAILURE() << key << " not in " << json;
    return NAN;
  }
  return match[1] == "null" ? NAN : std::stod(match[1]);
}

double bisect(const std::function<double(double)>& f, double a, double b) {
  const bool at_a = f(a) < 0;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((f(m) < 0) == at_a ? a : b) = m;
  }
  return 0.5 * (a + b);
}

// wn = 2 rad/s, zeta = 0.3: 4 / (s^2 + 1.2 s + 4), a unit step at t = 0.5 s, in the file
// `name`.yaml. Each test writes its own: ctest runs this binary's tests in parallel, and one
// test's rewrite of a shared file would be another's truncated diagram.
std::string second_order_diagram(const std::string& name) {
  const std::string path = ::testing::TempDir() + name + ".yaml";
  std::ofstream(path) << "rigflow: 1\nname: second_order\nblocks:\n"
                         "  setpoint: {type: step, time: 0.5}\n"
                         "  plant: {type: transfer_function, num: [4], den: [1, 1.2, 4]}\n"
                         "wires: [setpoint.out -> plant.in]\nlog: [setpoint.out]\n"
                         "simulation: {t_end: 30.5, dt_out: 1 ms, solver: {method: bdf, rtol: 1e-11, atol: 1e-13}}\n";
  return path;
}

TEST(RunMetrics, SimulatedSecondOrderStepMatchesTheClosedForm) {
  const double zeta = 0.3, wn = 2, root = std::sqrt(1 - zeta * zeta), wd = wn * root;
  const auto y = [&](double t) {
    return 1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / root * std::sin(wd * t));
  };
  const std::string out = ::testing::TempDir() + "run_metrics.csv";
  const CommandResult result = run_rigflow("run --json " + second_order_diagram("run_metrics_closed_form") + " --out " +
                                           out + " --metrics plant.out --metrics-reference setpoint");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string& json = result.out;
  EXPECT_NEAR(metric(json, "step_time"), 0.5, 1e-12);
  EXPECT_NEAR(metric(json, "overshoot"), 100 * std::exp(-pi * zeta / root), 1e-4);
  EXPECT_NEAR(metric(json, "peak_time"), pi / wd, 1e-5);
  const double tp = pi / wd;
  const double rise =
      bisect([&](double t) { return y(t) - 0.9; }, 0, tp) - bisect([&](double t) { return y(t) - 0.1; }, 0, tp);
  EXPECT_NEAR(metric(json, "rise_time"), rise, 1e-5);
  double last = 10;
  while (std::abs(y(last) - 1) <= 0.02) last -= 1e-4;
  EXPECT_NEAR(metric(json, "settling_time"),
              bisect([&](double t) { return std::abs(y(t) - 1) - 0.02; }, last, last + 1e-4), 1e-5);
  EXPECT_NEAR(metric(json, "steady_state_error"), 1 - y(30), 1e-8);
  EXPECT_NEAR(metric(json, "undershoot"), 0, 1e-6);
  const CommandResult text = run_rigflow("run " + second_order_diagram("run_metrics_closed_form") + " --out " + out +
                                         " --metrics plant.out --settling-band 0.05 --step-time 0.5");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("settling time (5 % band)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("overshoot: 37.2"), std::string::npos) << text.out;
}

TEST(RunMetrics, BadSignalsGetClearErrors) {
  const std::string path = second_order_diagram("run_metrics_bad_signals"),
                    out = " --out " + ::testing::TempDir() + "run_metrics_bad.csv";
  CommandResult r = run_rigflow("run " + path + out + " --metrics plnt.out");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--metrics plnt.out: no block called 'plnt' (did you mean 'plant'?)"), std::string::npos)
      << r.err;
  r = run_rigflow("run " + path + out + " --metrics plant.y");
  EXPECT_NE(r.err.find("has no output 'y'"), std::string::npos) << r.err;
  r = run_rigflow("run " + path + out + " --metrics setpoint --step-time 1");  // flat from t = 1 on
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no step to measure"), std::string::npos) << r.err;
}

}  // namespace run_metrics_test
}  // namespace rigflow::testing
