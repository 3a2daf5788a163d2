// The loader (framework/loader.*): what it makes of a file (the DiagramSpec: leaf blocks under
// their instance prefixes, each item with the place it was written), errors placed inside
// nested subsystems, and subsystems end to end: inline, from a file, several instances with
// their own parameters, nested, and element selection through their ports. Each diagram with
// subsystems is compared with the same diagram written flat (and, where there is one, with the
// analytic solution).
#include <algorithm>
#include <cmath>
#include <map>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// Diagrams given as text are named as if they lived beside the subsystem files, so that
// `file: lag.yaml` resolves there.
std::unique_ptr<CompiledDiagram> compile_here(const std::string& yaml) {
  return compile_text(yaml, source_path("tests/diagrams/subsystems/diagram.yaml"));
}

ResultTable run(const CompiledDiagram& compiled) { return simulate(compiled); }

// Asserts two runs logged the same columns (under possibly different labels) with the same values.
void expect_same(const ResultTable& nested, const std::vector<std::string>& nested_labels, const ResultTable& flat,
                 const std::vector<std::string>& flat_labels) {
  ASSERT_EQ(nested.rows(), flat.rows());
  ASSERT_EQ(nested_labels.size(), flat_labels.size());
  for (size_t c = 0; c < nested_labels.size(); ++c) {
    const auto a = nested.series(nested_labels[c]);
    const auto b = flat.series(flat_labels[c]);
    for (int r = 0; r < nested.rows(); ++r)
      ASSERT_NEAR(a[r], b[r], 1e-12) << nested_labels[c] << " vs " << flat_labels[c] << " at t = " << nested.times()[r];
  }
}

const char* kSettings = R"(
simulation: {t_end: 3, dt_out: 0.05, solver: {rtol: 1e-10, atol: 1e-12}}
)";

// Where `needle` first occurs in `text`, as the 1-based line and column a placed error names.
SourceLocation place_of(const std::string& text, const std::string& needle, const std::string& file) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  const std::size_t line_start = text.rfind('\n', at);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  const int column = static_cast<int>(at - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  return {file, line, column};
}

const char* kNested = R"(rigflow: 1
blocks:
  u: {type: constant, value: 2}
  outer:
    type: subsystem
    ports: {inputs: [a], outputs: [b]}
    blocks:
      inner:
        type: subsystem
        ports: {inputs: [x], outputs: [y]}
        blocks:
          twice: {type: gain, k: 2}
        wires: [x -> twice.in, twice.out -> y]
      plus: {type: gain, k: 1}
    wires: [a -> inner.x, inner.y -> plus.in, plus.out -> b]
wires: [u.out -> outer.a]
log: [outer.b]
)";

TEST(Loader, SubsystemsExpandToLeafBlocksUnderTheirInstancePrefixes) {
  const DiagramSpec spec = load_diagram_text(kNested, "nested.yaml");
  std::vector<std::string> names;
  for (const BlockSpec& b : spec.blocks) names.push_back(b.name);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"outer/inner/twice", "outer/plus", "u"}));
  // Each block is placed at its own name in the text, however deep it sits.
  const std::map<std::string, std::string> written = {
      {"u", "u: {type"}, {"outer/plus", "plus: {type"}, {"outer/inner/twice", "twice: {type"}};
  for (const BlockSpec& b : spec.blocks) {
    EXPECT_EQ(b.type, b.name == "u" ? "constant" : "gain") << b.name;
    const SourceLocation expected = place_of(kNested, written.at(b.name), "nested.yaml");
    EXPECT_EQ(b.where.line, expected.line) << b.name;
    EXPECT_EQ(b.where.column, expected.column) << b.name;
  }
  // Both instances' ports remain as pass-throughs, one per port.
  std::vector<std::string> ports;
  for (const PassThroughSpec& p : spec.pass_throughs) ports.push_back(p.block + "." + p.port + (p.is_input ? " in" : " out"));
  std::sort(ports.begin(), ports.end());
  EXPECT_EQ(ports, (std::vector<std::string>{"outer.a in", "outer.b out", "outer/inner.x in", "outer/inner.y out"}));
}

TEST(Loader, NestedSubsystemsComputeWhatTheirBlocksSay) {
  // u = 2 through k = 2 then k = 1: the logged subsystem output is 4 at every instant.
  const ResultTable table = simulate_text(std::string(kNested) + "simulation: {t_end: 1, dt_out: 0.5}\n");
  ASSERT_EQ(table.labels().size(), 1u);
  for (double y : table.series(table.labels()[0])) EXPECT_EQ(y, 4.0);
}

TEST(Loader, WireEndsArePlacedWhereTheyAreWritten) {
  const DiagramSpec spec = load_diagram_text(kNested, "nested.yaml");
  int checked = 0;
  for (const WireSpec& w : spec.wires) {
    if (w.from.block != "u") continue;  // the top-level wire: "u.out -> outer.a"
    const SourceLocation from = place_of(kNested, "u.out -> outer.a", "nested.yaml");
    EXPECT_EQ(w.from.where.line, from.line);
    EXPECT_EQ(w.from.where.column, from.column);
    EXPECT_EQ(w.to.where.line, from.line);
    EXPECT_EQ(w.to.where.column, from.column + static_cast<int>(std::string("u.out -> ").size()));
    ++checked;
  }
  EXPECT_EQ(checked, 1);
}

TEST(Loader, AnErrorInsideANestedSubsystemIsPlacedAtItsKey) {
  std::string text = kNested;
  text.replace(text.find("twice: {type: gain, k: 2}"), 25, "twice: {type: gain, kk: 2}");
  const SourceLocation key = place_of(text, "kk: 2", "nested.yaml");
  const std::string message = load_error(text, "nested.yaml");
  EXPECT_EQ(message.rfind(key.str() + ": error: unknown key 'kk'", 0), 0u) << message << "\nexpected at " << key.str();
}

TEST(Loader, AnUnknownKeyInASubsystemIsPlacedAndSuggestsTheRightOne) {
  std::string text = kNested;
  text.replace(text.find("    wires: [a -> inner.x"), 10, "    wries:");
  const SourceLocation key = place_of(text, "wries:", "nested.yaml");
  const std::string message = load_error(text, "nested.yaml");
  EXPECT_EQ(message.rfind(key.str() + ": error: unknown key 'wries'", 0), 0u) << message << "\nexpected at " << key.str();
  EXPECT_NE(message.find("did you mean 'wires'?"), std::string::npos) << message;
}

TEST(Subsystem, InlineEqualsFlatAndTheAnalyticLag) {
  auto nested = compile_here(std::string(R"(
rigflow: 1
blocks:
  u: {type: constant, value: 1}
  lag:
    type: subsystem
    parameters: {tau: 0.5}
    ports: {inputs: [input], outputs: [output]}
    blocks:
      error: {type: sum, signs: "+-"}
      rate:  {type: gain, k: 1/tau}
      state: {type: integrator, x0: 0}
    wires:
      - input -> error.in0
      - state.out -> error.in1
      - error.out -> rate.in
      - rate.out -> state.in
      - state.out -> output
wires: [u.out -> lag.input]
log: [lag.output]
)") + kSettings);
  auto flat = compile_here(std::string(R"(
rigflow: 1
blocks:
  u: {type: constant, value: 1}
  error: {type: sum, signs: "+-"}
  rate:  {type: gain, k: 2}
  state: {type: integrator, x0: 0}
wires:
  - u.out -> error.in0
  - state.out -> error.in1
  - error.out -> rate.in
  - rate.out -> state.in
log: [state.out]
)") + kSettings);
  // Only leaf blocks are compiled; their names carry the instance prefix.
  EXPECT_EQ(nested->diagram().num_blocks(), 4);
  EXPECT_GE(nested->diagram().block_index("lag/state"), 0);
  const ResultTable a = run(*nested), b = run(*flat);
  // Logging the subsystem port logs the block output behind it.
  ASSERT_EQ(a.labels(), std::vector<std::string>{"lag/state.out[0]"});
  expect_same(a, {"lag/state.out[0]"}, b, {"state.out[0]"});
  const auto y = a.series("lag/state.out[0]");
  for (int r = 0; r < a.rows(); ++r) EXPECT_NEAR(y[r], 1 - std::exp(-a.times()[r] / 0.5), 1e-8);
}

TEST(Subsystem, FromFileSeveralInstancesWithTheirOwnParameters) {
  auto nested = compile_here(std::string(R"(
rigflow: 1
blocks:
  u: {type: constant, value: 1}
  fast: {type: subsystem, file: lag.yaml, parameters: {tau: 0.2 s}}
  slow: {type: subsystem, file: lag.yaml, parameters: {tau: 2 s}}
  default: {type: subsystem, file: lag.yaml}
wires:
  - u.out -> fast.u
  - u.out -> slow.u
  - u.out -> default.u
log: [fast.y, slow.y, default.y]
)") + kSettings);
  auto flat = compile_here(std::string(R"(
rigflow: 1
blocks:
  u: {type: constant, value: 1}
  e1: {type: sum, signs: "+-"}
  k1: {type: gain, k: 5}
  x1: {type: integrator}
  e2: {type: sum, signs: "+-"}
  k2: {type: gain, k: 0.5}
  x2: {type: integrator}
  e3: {type: sum, signs: "+-"}
  k3: {type: gain, k: 1}
  x3: {type: integrator}
wires:
  - u.out -> e1.in0
  - x1.out -> e1.in1
  - e1.out -> k1.in
  - k1.out -> x1.in
  - u.out -> e2.in0
  - x2.out -> e2.in1
  - e2.out -> k2.in
  - k2.out -> x2.in
  - u.out -> e3.in0
  - x3.out -> e3.in1
  - e3.out -> k3.in
  - k3.out -> x3.in
log: [x1.out, x2.out, x3.out]
)") + kSettings);
  EXPECT_EQ(nested->diagram().num_blocks(), 10);
  const ResultTable a = run(*nested), b = run(*flat);
  expect_same(a, {"fast/state.out[0]", "slow/state.out[0]", "default/state.out[0]"}, b,
              {"x1.out[0]", "x2.out[0]", "x3.out[0]"});
  const auto slow = a.series("slow/state.out[0]");
  for (int r = 0; r < a.rows(); ++r) EXPECT_NEAR(slow[r], 1 - std::exp(-a.times()[r] / 2), 1e-8);
}

// two_lags.yaml instantiates lag.yaml twice; instantiated here twice again, with parameters
// passed down two levels. Two equal lags in series: y = 1 - (1 + t/tau) exp(-t/tau).
TEST(Subsystem, NestedTwoLevelsDeep) {
  auto compiled = compile_here(std::string(R"(
rigflow: 1
parameters:
  tau: 0.4 s
blocks:
  u: {type: constant, value: 1}
  equal: {type: subsystem, file: two_lags.yaml, parameters: {first: tau, second: tau}}
  mixed: {type: subsystem, file: two_lags.yaml, parameters: {first: 0.5, second: 0.25}}
wires:
  - u.out -> equal.u
  - u.out -> mixed.u
log: [equal.y, equal.middle, mixed.y]
)") + kSettings);
  EXPECT_GE(compiled->diagram().block_index("equal/a/state"), 0);
  EXPECT_GE(compiled->diagram().block_index("mixed/b/rate"), 0);
  const ResultTable table = run(*compiled);
  ASSERT_EQ(table.labels(),
            (std::vector<std::string>{"equal/b/state.out[0]", "equal/a/state.out[0]", "mixed/b/state.out[0]"}));
  const double tau = 0.4, t1 = 0.5, t2 = 0.25;
  for (int r = 0; r < table.rows(); ++r) {
    const double t = table.times()[r];
    EXPECT_NEAR(table.value(r, 0), 1 - (1 + t / tau) * std::exp(-t / tau), 1e-8) << t;
    EXPECT_NEAR(table.value(r, 1), 1 - std::exp(-t / tau), 1e-8) << t;
    // Distinct time constants: y = 1 - (t1 e^{-t/t1} - t2 e^{-t/t2}) / (t1 - t2).
    EXPECT_NEAR(table.value(r, 2), 1 - (t1 * std::exp(-t / t1) - t2 * std::exp(-t / t2)) / (t1 - t2), 1e-8) << t;
  }
}

// pick.yaml selects elements of its input port and its outputs are selected from outside.
TEST(Subsystem, ElementSelectionThroughPorts) {
  auto nested = compile_here(std::string(R"(
rigflow: 1
blocks:
  c: {type: constant, value: [1, 2, 3]}
  p: {type: subsystem, file: pick.yaml}
  second: {type: integrator}
  first: {type: integrator}
wires:
  - c.out -> p.u
  - p.y[1] -> second.in
  - p.first -> first.in
log: [p.y, second.out, first.out, "p.y[0]"]
)") + kSettings);
  auto flat = compile_here(std::string(R"(
rigflow: 1
blocks:
  c: {type: constant, value: [1, 2, 3]}
  scale: {type: gain, k: 10}
  second: {type: integrator}
  first: {type: integrator}
wires:
  - c.out[1:3] -> scale.in
  - scale.out[1] -> second.in
  - c.out[0] -> first.in
log: [scale.out, second.out, first.out, "scale.out[0]"]
)") + kSettings);
  const ResultTable a = run(*nested), b = run(*flat);
  ASSERT_EQ(a.labels(), (std::vector<std::string>{"p/scale.out[0]", "p/scale.out[1]", "second.out[0]",
                                                  "first.out[0]", "p/scale.out[0]"}));
  ASSERT_EQ(a.rows(), b.rows());
  for (int r = 0; r < a.rows(); ++r)
    for (int c = 0; c < 5; ++c) ASSERT_NEAR(a.value(r, c), b.value(r, c), 1e-12);
  // By hand: y = 10 * [2, 3]; second = 30 t; first = t.
  const int last = a.rows() - 1;
  EXPECT_DOUBLE_EQ(a.value(last, 0), 20.0);
  EXPECT_DOUBLE_EQ(a.value(last, 1), 30.0);
  EXPECT_NEAR(a.value(last, 2), 30.0 * 3, 1e-9);
  EXPECT_NEAR(a.value(last, 3), 3.0, 1e-9);
}

TEST(Subsystem, UnknownInstanceParameterOrPortIsReported) {
  const std::string file = source_path("tests/diagrams/subsystems/diagram.yaml");
  const std::string bad_parameter = load_error(R"(
rigflow: 1
blocks:
  u: {type: constant, value: 1}
  lag: {type: subsystem, file: lag.yaml, parameters: {tua: 1}}
wires: [u.out -> lag.u]
)", file);
  EXPECT_NE(bad_parameter.find("diagram.yaml:5:55: error: subsystem 'lag': "), std::string::npos) << bad_parameter;
  EXPECT_NE(bad_parameter.find("lag.yaml declares no parameter 'tua' (did you mean 'tau'?)"), std::string::npos)
      << bad_parameter;
  const std::string bad_port = load_error(R"(
rigflow: 1
blocks:
  u: {type: constant, value: 1}
  lag: {type: subsystem, file: lag.yaml}
wires: [u.out -> lag.in]
)", file);
  EXPECT_NE(bad_port.find("diagram.yaml:6:18: error: block 'lag' has no input 'in' (did you mean 'u'?)"), std::string::npos)
      << bad_port;
}

}  // namespace
}  // namespace rigflow::testing
