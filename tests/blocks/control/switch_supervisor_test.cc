// The switch_supervisor block: the mode index and the command it passes on, named expression
// outputs, guards (<, <=, >, >=, and/or, parentheses) located exactly by CVODE against analytic
// crossing times, dwell time, hysteresis, the initial mode, direct feedthrough, placed errors,
// and evaluation without allocation.
#include "blocks/control/switch_supervisor.h"

#include <algorithm>
#include <cmath>

#include "framework/block_evaluator.h"
#include "tests/blocks/allocation_count.h"  // the counting operator new: bumpless_transfer_test.cc
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// Three modes a -> b -> c on the measurement u, each passing its own 2-wide command.
SupervisorSettings three_modes() {
  SupervisorSettings s;
  s.inputs = {{"u", {"u"}}};
  s.modes = {"a", "b", "c"};
  s.transitions = {{"a", "b", "u > 1", 0.0}, {"b", "c", "u > 2", 0.0}, {"c", "a", "u < 0", 0.0}};
  s.commands = {{"a", "ca"}, {"b", "cb"}, {"c", "cc"}};
  s.command_width = 2;
  return s;
}

TEST(SwitchSupervisor, ModeIndexAndTheSelectedCommandPerMode) {
  SwitchSupervisor block(three_modes());
  ASSERT_EQ(block.inputs().size(), 4u);  // u, then the command ports in order
  EXPECT_EQ(block.input_index("ca"), 1);
  EXPECT_EQ(block.input_index("cb"), 2);
  EXPECT_EQ(block.input_index("cc"), 3);
  ASSERT_EQ(block.outputs().size(), 2u);
  EXPECT_EQ(block.output_index("mode"), 0);
  EXPECT_EQ(block.output_index("out"), 1);
  EXPECT_EQ(block.outputs()[1].width, 2);
  EXPECT_EQ(block.num_zero_crossings(), 3);
  BlockEvaluator evaluator(block);
  evaluator.set_input(1, vec({10, 11}));
  evaluator.set_input(2, vec({20, 21}));
  evaluator.set_input(3, vec({30, 31}));
  auto at = [&](double u) {
    evaluator.set_input(0, vec({u}));
    evaluator.update_modes();
    return std::make_pair(evaluator.output(0)[0], evaluator.output(1));
  };
  // Before the run starts (modes all 0) the initial mode is reported.
  EXPECT_EQ(evaluator.output(0)[0], 0.0);
  EXPECT_EQ(evaluator.output(1), vec({10, 11}));
  auto [m0, out0] = at(0.5);
  EXPECT_EQ(m0, 0.0);
  EXPECT_EQ(out0, vec({10, 11}));
  auto [m1, out1] = at(1.5);
  EXPECT_EQ(m1, 1.0);
  EXPECT_EQ(out1, vec({20, 21}));
  auto [m2, out2] = at(2.5);
  EXPECT_EQ(m2, 2.0);
  EXPECT_EQ(out2, vec({30, 31}));
  auto [m3, out3] = at(1.5);  // c leaves only for u < 0
  EXPECT_EQ(m3, 2.0);
  EXPECT_EQ(out3, vec({30, 31}));
  auto [m4, out4] = at(-1.0);
  EXPECT_EQ(m4, 0.0);
  EXPECT_EQ(out4, vec({10, 11}));
  // Without a dwell time the mode settles through several transitions at one instant.
  auto [m5, out5] = at(3.0);
  EXPECT_EQ(m5, 2.0);
  EXPECT_EQ(out5, vec({30, 31}));
}

TEST(SwitchSupervisor, ModesSharingACommandPortShareOneInput) {
  SupervisorSettings s = three_modes();
  s.commands = {{"a", "hold"}, {"b", "move"}, {"c", "hold"}};
  s.command_width = 1;
  SwitchSupervisor block(s);
  ASSERT_EQ(block.inputs().size(), 3u);
  BlockEvaluator evaluator(block);
  evaluator.set_input(1, vec({-7}));
  evaluator.set_input(2, vec({9}));
  evaluator.set_input(0, vec({1.5}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(1)[0], 9.0);
  evaluator.set_input(0, vec({2.5}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 2.0);
  EXPECT_EQ(evaluator.output(1)[0], -7.0);
}

TEST(SwitchSupervisor, NamedExpressionOutputs) {
  SupervisorSettings s;
  s.inputs = {{"x", {"p", "q"}}};
  s.parameters = {{"k", 3.0}};
  s.has_threshold = true;
  s.threshold = 0.25;
  s.coefficients = vec({2.0, -5.0});
  s.expressions = {{"lin", "c1*p + c2*q + k"}, {"sq", "lin*lin - t + threshold"}};
  s.modes = {"only"};
  SwitchSupervisor block(s);
  ASSERT_EQ(block.outputs().size(), 3u);  // mode, lin, sq; no 'out' without commands
  EXPECT_EQ(block.output_index("lin"), 1);
  EXPECT_EQ(block.output_index("sq"), 2);
  EXPECT_EQ(block.output_index("out"), -1);
  BlockEvaluator evaluator(block);
  const double p = 0.7, q = -1.3, t = 2.5;
  evaluator.set_input(0, vec({p, q}));
  evaluator.set_time(t);
  const double lin = 2.0 * p - 5.0 * q + 3.0;
  EXPECT_NEAR(evaluator.output(1)[0], lin, 1e-14);
  EXPECT_NEAR(evaluator.output(2)[0], lin * lin - t + 0.25, 1e-13);
}

TEST(SwitchSupervisor, InitialMode) {
  SupervisorSettings s = three_modes();
  s.initial_mode = "b";
  SwitchSupervisor block(s);
  BlockEvaluator evaluator(block);
  evaluator.set_input(3, vec({30, 31}));
  evaluator.set_input(2, vec({20, 21}));
  evaluator.set_input(0, vec({0.5}));  // a's guard would hold nothing; b's (u > 2) does not hold
  EXPECT_EQ(evaluator.output(0)[0], 1.0);  // reported before the run starts too
  evaluator.update_modes();
  EXPECT_EQ(evaluator.modes()[0], 2);  // stored as index + 1
  EXPECT_EQ(evaluator.output(0)[0], 1.0);
  EXPECT_EQ(evaluator.output(1), vec({20, 21}));
  // An initial mode whose guard already holds leaves at once.
  SupervisorSettings leaving = three_modes();
  leaving.initial_mode = "b";
  SwitchSupervisor block2(leaving);
  BlockEvaluator evaluator2(block2);
  evaluator2.set_input(0, vec({2.5}));
  evaluator2.update_modes();
  EXPECT_EQ(evaluator2.output(0)[0], 2.0);
}

TEST(SwitchSupervisor, DirectFeedthroughClaims) {
  SupervisorSettings s = three_modes();
  s.inputs = {{"u", {"u"}}, {"w", {"w"}}};
  s.expressions = {{"e", "u + w"}};
  SwitchSupervisor block(s);
  const int mode = block.output_index("mode"), e = block.output_index("e"), out = block.output_index("out");
  ASSERT_EQ(block.inputs().size(), 5u);
  const int u = block.input_index("u"), w = block.input_index("w");
  for (int i = 0; i < 5; ++i) {
    const bool measurement = i == u || i == w;
    EXPECT_FALSE(block.has_direct_feedthrough(mode, i)) << i;  // the mode changes only at events
    EXPECT_EQ(block.has_direct_feedthrough(e, i), measurement) << i;
    EXPECT_EQ(block.has_direct_feedthrough(out, i), !measurement) << i;
  }
}

TEST(SwitchSupervisor, ZeroCrossingsArePositiveWhereTheGuardHolds) {
  SupervisorSettings s;
  s.inputs = {{"u", {"u"}}, {"v", {"v"}}};
  s.modes = {"a", "b"};
  // z = min(u - 1, 3 - v) in a; the b -> a transition is not watched while in a.
  s.transitions = {{"a", "b", "u > 1 and v <= 3", 0.0}, {"b", "a", "u < 0 or v >= 5", 0.25}};
  SwitchSupervisor block(s);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.4}));
  evaluator.set_input(1, vec({2.0}));
  evaluator.update_modes();
  Eigen::VectorXd z = evaluator.zero_crossings();
  EXPECT_NEAR(z[0], std::min(0.4 - 1.0, 3.0 - 2.0), 1e-15);
  EXPECT_LT(z[1], 0);
  evaluator.set_input(0, vec({1.5}));
  evaluator.update_modes();
  ASSERT_EQ(evaluator.modes()[0], 2);
  // In b: z = max(0 - u - h, v - 5 - h) with h = 0.25, and a -> b is not watched.
  evaluator.set_input(0, vec({0.1}));
  evaluator.set_input(1, vec({4.0}));
  z = evaluator.zero_crossings();
  EXPECT_LT(z[0], 0);
  EXPECT_NEAR(z[1], std::max(-0.1 - 0.25, 4.0 - 5.0 - 0.25), 1e-15);
}

// CVODE can stop with a strict guard's z exactly 0 (a ramp crossing its level, or a signal whose
// deviation from the level is below its rounding) and never reports that crossing again. The
// rising crossing must take the transition.
TEST(SwitchSupervisor, ARisingCrossingExactlyOnAStrictGuardTakesTheTransition) {
  SupervisorSettings s;
  s.inputs = {{"u", {"u"}}};
  s.modes = {"a", "b"};
  s.transitions = {{"a", "b", "u > 0.5", 0.0}, {"b", "a", "u < 0.5", 0.0}};
  SwitchSupervisor block(s);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.5}));
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 0.0);  // u > 0.5 does not hold at 0.5
  EXPECT_EQ(evaluator.zero_crossings()[0], 0.0);
  evaluator.fire_zero_crossing(0, +1);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 1.0);
  // A falling crossing, or one of a transition not leaving the active mode, takes nothing.
  evaluator.fire_zero_crossing(1, -1);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 1.0);
  evaluator.fire_zero_crossing(0, +1);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 1.0);
  evaluator.fire_zero_crossing(1, +1);
  evaluator.update_modes();
  EXPECT_EQ(evaluator.output(0)[0], 0.0);
}

// Runs `yaml` and returns the simulator's event times and the logged supervisor.mode.
struct RunResult {
  std::vector<double> events, times, mode;
};
RunResult run(const std::string& yaml) {
  auto compiled = compile_text(yaml);
  const auto [table, events] = simulate_with_events(*compiled);
  return RunResult{events, table.times(), table.series("s.mode[0]")};
}

// The times at which the logged mode differs from the previous row's must match `switches`:
// one change between consecutive output rows around each analytic time, and none elsewhere.
void expect_mode_history(const RunResult& r, const std::vector<double>& switches, const std::vector<double>& modes) {
  ASSERT_EQ(modes.size(), switches.size() + 1);
  for (size_t i = 0; i < r.times.size(); ++i) {
    const double t = r.times[i];
    size_t k = 0;
    while (k < switches.size() && t > switches[k]) ++k;
    // Rows within 1e-6 of a switch may be on either side; skip them.
    bool near = false;
    for (double s : switches) near = near || std::abs(t - s) < 1e-6;
    if (!near && r.mode[i] != modes[k]) {
      ADD_FAILURE() << "mode " << r.mode[i] << " at t = " << t << ", expected " << modes[k];
      return;  // one report per run
    }
  }
}

// Each analytic time must be an event time to 1e-8, and there are no other events.
void expect_events(const RunResult& r, const std::vector<double>& expected) {
  ASSERT_EQ(r.events.size(), expected.size()) << "first event " << (r.events.empty() ? -1.0 : r.events[0]);
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(r.events[i], expected[i], 1e-8) << i;
}

std::string two_mode_diagram(const std::string& sources, const std::string& supervisor_extra,
                             const std::string& wires, double t_end) {
  return "rigflow: 1\nname: supervised\nblocks:\n" + sources +
         "  s:\n    type: switch_supervisor\n    modes: [a, b]\n" + supervisor_extra + "wires:\n" + wires +
         "log: [s.mode]\nsimulation:\n  t_end: " + std::to_string(t_end) +
         "\n  dt_out: 0.01\n  solver: {method: bdf, rtol: 1e-10, atol: 1e-12}\n";
}

const char* kSine = "  u: {type: sine, amplitude: 1, frequency: 1/(2*pi)}\n";  // u = sin t

TEST(SwitchSupervisor, LessThanGuardIsLocatedExactly) {
  // sin t < -0.5 first at t = 7 pi / 6.
  const RunResult r = run(two_mode_diagram(kSine,
                                     "    inputs: {u: 1}\n    transitions:\n"
                                     "      - {from: a, to: b, guard: \"u < -0.5\"}\n",
                                     "  - u.out -> s.u\n", 5.0));
  expect_events(r, {7 * M_PI / 6});
  expect_mode_history(r, {7 * M_PI / 6}, {0, 1});
}

TEST(SwitchSupervisor, LessOrEqualGuardOnARampIsLocatedExactly) {
  // r = 2 - 0.3 t <= 0.65 from t = 4.5 on.
  const RunResult r = run(two_mode_diagram("  r: {type: ramp, slope: -0.3, initial_value: 2}\n",
                                     "    inputs: {r: 1}\n    transitions:\n"
                                     "      - {from: a, to: b, guard: \"r <= 0.65\"}\n",
                                     "  - r.out -> s.r\n", 6.0));
  expect_events(r, {4.5});
  expect_mode_history(r, {4.5}, {0, 1});
}

TEST(SwitchSupervisor, GreaterThanGuardOnARampIsLocatedExactly) {
  // A strict guard on a linear signal: the root finder may stop with z exactly 0, where the
  // strict comparison does not hold yet; the transition must still be taken there.
  for (double level : {0.45, 0.5, 0.6, 0.75, 0.9, 1.2, 1.35}) {
    SCOPED_TRACE(level);
    const RunResult r = run(two_mode_diagram("  r: {type: ramp, slope: 0.3}\n",
                                       "    inputs: {r: 1}\n    parameters: {level: " + std::to_string(level) +
                                           "}\n    transitions:\n"
                                           "      - {from: a, to: b, guard: \"r > level\"}\n",
                                       "  - r.out -> s.r\n", 5.0));
    expect_events(r, {level / 0.3});
    expect_mode_history(r, {level / 0.3}, {0, 1});
  }
}

TEST(SwitchSupervisor, GreaterOrEqualGuardOnASineIsLocatedExactly) {
  // sin t >= sqrt(3)/2 first at t = pi/3 (the non-strict guard holds on the crossing itself).
  const RunResult r = run(two_mode_diagram(kSine,
                                     "    inputs: {u: 1}\n    transitions:\n"
                                     "      - {from: a, to: b, guard: \"u >= sqrt(3)/2\"}\n"
                                     "      - {from: b, to: a, guard: \"u < sqrt(3)/2 - 0.1\"}\n",
                                     "  - u.out -> s.u\n", 3.0));
  // back to a when sin t < sqrt(3)/2 - 0.1 after pi/2: t = pi - asin(sqrt(3)/2 - 0.1)
  const double back = M_PI - std::asin(std::sqrt(3.0) / 2 - 0.1);
  expect_events(r, {M_PI / 3, back});
  expect_mode_history(r, {M_PI / 3, back}, {0, 1, 0});
}

// u = sin t, r = t (a ramp). (u > 0.9 or u < -0.9) and r > 2.1: sin t > 0.9 only on
// (asin 0.9, pi - asin 0.9) = (1.12, 2.02), before r > 2.1; so the first switch is where
// sin t < -0.9, at t = pi + asin 0.9. Without the parentheses `and` binds tighter: u > 0.9 alone
// holds first, at t = asin 0.9.
std::string and_or_diagram(const std::string& guard) {
  return two_mode_diagram(std::string(kSine) + "  r: {type: ramp, slope: 1}\n",
                          "    inputs: {u: 1, r: 1}\n    transitions:\n      - {from: a, to: b, guard: \"" + guard +
                              "\"}\n",
                          "  - u.out -> s.u\n  - r.out -> s.r\n", 5.0);
}

TEST(SwitchSupervisor, AndOrWithParenthesesAreLocatedExactly) {
  const double expected = M_PI + std::asin(0.9);
  const RunResult grouped = run(and_or_diagram("(u > 0.9 or u < -0.9) and r > 2.1"));
  expect_events(grouped, {expected});
  expect_mode_history(grouped, {expected}, {0, 1});
  // The same with the symbols && and ||, and redundant parentheses around a comparison.
  const RunResult symbols = run(and_or_diagram("((u > 0.9) || (u < -0.9)) && (r > 2.1)"));
  expect_events(symbols, {expected});
}

TEST(SwitchSupervisor, AndBindsTighterThanOr) {
  const RunResult r = run(and_or_diagram("u > 0.9 or u < -0.9 and r > 2.1"));
  expect_events(r, {std::asin(0.9)});
  expect_mode_history(r, {std::asin(0.9)}, {0, 1});
}

TEST(SwitchSupervisor, DwellTimeDelaysEveryTransition) {
  // a -> b when sin t > 0.5 (first at pi/6, after the initial mode's dwell of 0.4 s); b -> a
  // whenever u > 0, so each later transition waits exactly the dwell: a at pi/6 + 0.4, b at
  // pi/6 + 0.8, ... while sin(pi/6 + 0.4 k) > 0.5 (k = 2, 4); at pi/6 + 2.4 it is 0.21, so the
  // run stays in a until t_end = 3.4.
  const RunResult r = run(two_mode_diagram(kSine,
                                           "    inputs: {u: 1}\n    dwell: 0.4\n    transitions:\n"
                                           "      - {from: a, to: b, guard: \"u > 0.5\"}\n"
                                           "      - {from: b, to: a, guard: \"u > 0\"}\n",
                                           "  - u.out -> s.u\n", 3.4));
  const double t1 = M_PI / 6;
  ASSERT_LT(std::sin(t1 + 2.4), 0.5);
  const std::vector<double> expected = {t1, t1 + 0.4, t1 + 0.8, t1 + 1.2, t1 + 1.6, t1 + 2.0};
  expect_events(r, expected);
  expect_mode_history(r, expected, {0, 1, 0, 1, 0, 1, 0});
}

TEST(SwitchSupervisor, DwellTimeAppliesToTheInitialMode) {
  // With a dwell of 1 s, a -> b (sin t > 0.5 from pi/6 on) waits until t = 1 (sin 1 = 0.84);
  // b -> a (u > 0, holding) follows at t = 2; then sin t > 0.5 does not hold before t_end.
  const RunResult r = run(two_mode_diagram(kSine,
                                           "    inputs: {u: 1}\n    dwell: 1\n    transitions:\n"
                                           "      - {from: a, to: b, guard: \"u > 0.5\"}\n"
                                           "      - {from: b, to: a, guard: \"u > 0\"}\n",
                                           "  - u.out -> s.u\n", 3.4));
  expect_events(r, {1.0, 2.0});
  expect_mode_history(r, {1.0, 2.0}, {0, 1, 0});
}

TEST(SwitchSupervisor, DwellTimeWaitsForAGuardThatHoldsLater) {
  // a -> b at t = 1 as above; b -> a when u < 0.9 needs t > pi - asin 0.9 = 2.022, after the
  // dwell has ended at t = 2 (where sin t = 0.909): the dwell does not delay it further.
  const RunResult r = run(two_mode_diagram(kSine,
                                           "    inputs: {u: 1}\n    dwell: 1\n    transitions:\n"
                                           "      - {from: a, to: b, guard: \"u > 0.5\"}\n"
                                           "      - {from: b, to: a, guard: \"u < 0.9\"}\n",
                                           "  - u.out -> s.u\n", 2.5));
  ASSERT_GT(std::sin(2.0), 0.9);
  const double back = M_PI - std::asin(0.9);
  expect_events(r, {1.0, back});
  expect_mode_history(r, {1.0, back}, {0, 1, 0});
}

// u = 0.5 + amplitude sin(10 t + 0.3), thresholds 0.5 both ways.
std::string hover_diagram(double amplitude, double hysteresis) {
  const std::string h = std::to_string(hysteresis);
  return two_mode_diagram("  u: {type: sine, amplitude: " + std::to_string(amplitude) +
                              ", frequency: 10/(2*pi), phase: 0.3, bias: 0.5}\n",
                          "    inputs: {u: 1}\n    transitions:\n"
                          "      - {from: a, to: b, guard: \"u > 0.5\", hysteresis: " +
                              h + "}\n      - {from: b, to: a, guard: \"u < 0.5\", hysteresis: " + h + "}\n",
                          "  - u.out -> s.u\n", 2.0);
}

TEST(SwitchSupervisor, HysteresisStopsChatteringAroundTheThreshold) {
  // Without hysteresis (the positive control) every crossing of 0.5 switches: u(0) > 0.5, so
  // the run starts in b; then 10 t + 0.3 = k pi for k = 1..6 (t < 2).
  const RunResult plain = run(hover_diagram(0.01, 0.0));
  std::vector<double> crossings;
  std::vector<double> modes = {1};
  for (int k = 1; k <= 6; ++k) {
    crossings.push_back((k * M_PI - 0.3) / 10);
    modes.push_back(k % 2 == 1 ? 0 : 1);
  }
  expect_events(plain, crossings);
  expect_mode_history(plain, crossings, modes);
  // With a band of +-0.02, wider than the 0.01 the input hovers by: no switch at all.
  const RunResult banded = run(hover_diagram(0.01, 0.02));
  EXPECT_TRUE(banded.events.empty()) << banded.events.size() << " events";
  for (double m : banded.mode) EXPECT_EQ(m, 0.0);
}

TEST(SwitchSupervisor, HysteresisShiftsTheSwitchingLevels) {
  // u = 0.5 + 0.03 sin(10 t + 0.3), band 0.02: to b where sin(10 t + 0.3) > 2/3, back to a where
  // sin(10 t + 0.3) < -2/3.
  const RunResult r = run(hover_diagram(0.03, 0.02));
  const double s = std::asin(2.0 / 3.0);
  ASSERT_GT(0.3, 0.0);
  ASSERT_LT(0.3, s);  // at t = 0 the input is inside the band: the run starts in a
  std::vector<double> expected;
  std::vector<double> modes = {0};
  for (int k = 0; k < 4; ++k) {
    const double up = (2 * k * M_PI + s - 0.3) / 10, down = ((2 * k + 1) * M_PI + s - 0.3) / 10;
    if (up < 2.0) {
      expected.push_back(up);
      modes.push_back(1);
    }
    if (down < 2.0) {
      expected.push_back(down);
      modes.push_back(0);
    }
  }
  expect_events(r, expected);
  expect_mode_history(r, expected, modes);
}

std::string error_diagram(const std::string& transitions, const std::string& wire = "u.out -> s.u") {
  return "rigflow: 1\nname: bad\nblocks:\n  u: {type: constant, value: 0}\n  s:\n    type: switch_supervisor\n"
         "    inputs: {u: 1}\n    modes: [a, b]\n    transitions:\n" +
         transitions + "wires: [" + wire + "]\n";
}

TEST(SwitchSupervisor, BadGuardIsAPlacedError) {
  const std::string message = load_error(error_diagram("      - {from: a, to: b, guard: \"u > (1 +\"}\n"));
  EXPECT_EQ(message.rfind("test.yaml:5:3: error: block 's': ", 0), 0u) << message;
  EXPECT_NE(message.find("guard 'u > (1 +': cannot read '"), std::string::npos) << message;
  EXPECT_NE(message.find("Unexpected end of expression"), std::string::npos) << message;
  const std::string no_comparison = load_error(error_diagram("      - {from: a, to: b, guard: \"u + 1\"}\n"));
  EXPECT_EQ(no_comparison.rfind("test.yaml:5:3: error: block 's': ", 0), 0u) << no_comparison;
  EXPECT_NE(no_comparison.find("'u + 1' is not a comparison"), std::string::npos) << no_comparison;
  const std::string chained = load_error(error_diagram("      - {from: a, to: b, guard: \"0 < u < 1\"}\n"));
  EXPECT_NE(chained.find("chained comparisons are not supported"), std::string::npos) << chained;
}

TEST(SwitchSupervisor, UnknownModeIsAPlacedError) {
  const std::string message = load_error(error_diagram("      - {from: a, to: nowhere, guard: \"u > 1\"}\n"));
  EXPECT_EQ(message.rfind("test.yaml:5:3: error: block 's': ", 0), 0u) << message;
  EXPECT_NE(message.find("'transitions': no mode named 'nowhere'"), std::string::npos) << message;
  std::string initial = error_diagram("      - {from: a, to: b, guard: \"u > 1\"}\n");
  initial.replace(initial.find("    modes:"), 0, "    initial_mode: z\n");
  const std::string initial_message = load_error(initial);
  EXPECT_EQ(initial_message.rfind("test.yaml:5:3: error: block 's': ", 0), 0u) << initial_message;
  EXPECT_NE(initial_message.find("'initial_mode': no mode named 'z'"), std::string::npos) << initial_message;
}

TEST(SwitchSupervisor, UnknownInputNameIsAPlacedError) {
  // A guard naming a variable that no input defines.
  const std::string message = load_error(error_diagram("      - {from: a, to: b, guard: \"speed > 1\"}\n"));
  EXPECT_EQ(message.rfind("test.yaml:5:3: error: block 's': ", 0), 0u) << message;
  EXPECT_NE(message.find("guard 'speed > 1': cannot read 'speed '"), std::string::npos) << message;
  EXPECT_NE(message.find("Unexpected token \"speed\""), std::string::npos) << message;
  // A wire to an input port the supervisor does not have.
  const std::string port =
      load_error(error_diagram("      - {from: a, to: b, guard: \"u > 1\"}\n", "u.out -> s.speed"));
  // line 11, column 18: the wire's target inside "wires: [u.out -> s.speed]"
  EXPECT_EQ(port.rfind("test.yaml:11:18: error: block 's' has no input 'speed'", 0), 0u) << port;
}

TEST(SwitchSupervisor, EvaluationDoesNotAllocate) {
  SupervisorSettings s = three_modes();
  s.inputs = {{"u", {"u"}}, {"w", {"w"}}};
  s.parameters = {{"k", 2.0}};
  s.expressions = {{"e", "k*u + sin(w)"}};
  s.transitions = {{"a", "b", "(u > 1 or w < -1) and e >= 0", 0.1}, {"b", "c", "u > 2", 0.0},
                   {"c", "a", "u < 0", 0.0}};
  s.dwell = 0.5;
  SwitchSupervisor block(s);
  BlockEvaluator evaluator(block);
  evaluator.set_input(0, vec({0.0}));
  evaluator.set_input(1, vec({0.0}));
  evaluator.update_modes();
  Context context = evaluator.context();
  block.calc_outputs(context);  // warm-up outside the count
  block.calc_zero_crossings(context);
  const Eigen::VectorXd high = vec({2.5}), low = vec({-1.0}), zero = vec({0.0}), past_dwell = vec({1.0});
  int changes = 0;
  const long allocations = allocations_during([&] {
    for (int i = 0; i < 100; ++i) {
      evaluator.set_input(0, i % 2 == 0 ? high : low);  // a -> b -> c ... -> a: transitions taken
      evaluator.set_input(1, zero);
      evaluator.set_state(past_dwell);
      const int before = context.modes()[0];
      block.calc_outputs(context);
      block.calc_derivatives(context);
      block.calc_zero_crossings(context);
      block.update_modes(context);
      changes += context.modes()[0] != before;
    }
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(changes, 10);  // the mode machine really moved while counted
  // The counter itself works: a std::string of this size allocates.
  EXPECT_GT(allocations_during([] { std::string text(100, 'x'); }), 0);
}

// Found by the loader fuzzer: a supervisor without `modes` made yaml-cpp throw from the factory.
TEST(SwitchSupervisor, MissingModesIsAPlacedError) {
  const std::string message = load_error(R"(rigflow: 1
blocks:
  u: {type: constant, value: 0}
  s:
    type: switch_supervisor
    inputs: {u: 1}
wires: [u.out -> s.u]
)");
  EXPECT_NE(message.find("test.yaml:5:5: error: block 's': 'modes' must be a list of names"), std::string::npos)
      << message;
}

// Found by the loader fuzzer: an integer parameter far outside int's range (undefined cast).
TEST(BlockParameters, HugeIntegerIsAPlacedError) {
  const std::string message = load_error("rigflow: 1\nblocks:\n  m: {type: mux, inputs: 4.3e118}\n");
  EXPECT_NE(message.find("test.yaml:3:26: error: block 'm': 'inputs' must be an integer"), std::string::npos)
      << message;
}

}  // namespace
}  // namespace rigflow::testing
