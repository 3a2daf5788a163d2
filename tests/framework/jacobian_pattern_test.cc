// The Jacobian pattern composed from the block graph (framework/jacobian_pattern.h) against the
// dense finite-difference Jacobian: on every diagram in diagrams/ and on random diagrams, every
// entry finite differences find must be in the pattern. Each registered block type's own
// declaration is checked the same way (framework/jacobian_check.h), and the check itself is
// shown to name a block whose declaration misses an entry.
#include <filesystem>
#include <random>
#include <set>
#include <sstream>

#include "framework/analytic_jacobian.h"
#include "framework/column_groups.h"
#include "framework/jacobian_check.h"
#include "framework/jacobian_pattern.h"
#include "tests/support/block_fixtures.h"
#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace jacobian_pattern_test {

// Entries of the finite-difference Jacobian at the workspace's point that the pattern lacks.
std::vector<std::string> missing_entries(const CompiledDiagram& compiled, Workspace& ws, double t) {
  const JacobianPattern pattern = diagram_jacobian_pattern(compiled);
  const Eigen::MatrixXd jacobian = finite_difference_jacobian(compiled, ws, t);
  const std::vector<std::string> labels = compiled.state_labels();
  std::vector<std::string> missing;
  for (int i = 0; i < jacobian.rows(); ++i)
    for (int j = 0; j < jacobian.cols(); ++j)
      if (jacobian(i, j) != 0.0 && !pattern.contains(i, j))
        missing.push_back("d(" + labels[i] + ")/d(" + labels[j] + ") = " + std::to_string(jacobian(i, j)));
  return missing;
}

// Moves every state a little off its initial value, so that entries that vanish there show.
void shake_states(Workspace& ws, std::mt19937& random) {
  std::uniform_real_distribution<double> offset(-0.05, 0.05);
  for (Eigen::Index i = 0; i < ws.states.size(); ++i) ws.states[i] += offset(random) * (1.0 + std::abs(ws.states[i]));
}

std::vector<std::string> diagram_files() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("diagrams"))) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string text = file_text(entry.path().string());
    if (text.find("rigflow_rig: 1") == std::string::npos && text.find("rigflow_sweep: 1") == std::string::npos)
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(JacobianPattern, CompressedColumnsFromRows) {
  const JacobianPattern p = pattern_from_rows(3, {{2, 0, 0}, {}, {1}});
  EXPECT_EQ(p.nonzeros(), 3);
  EXPECT_TRUE(p.contains(0, 0));
  EXPECT_TRUE(p.contains(0, 2));
  EXPECT_TRUE(p.contains(2, 1));
  EXPECT_FALSE(p.contains(1, 1));
  EXPECT_EQ(p.upper_bandwidth(), 2);
  EXPECT_EQ(p.lower_bandwidth(), 1);
  const JacobianPattern d = p.with_diagonal();
  EXPECT_EQ(d.nonzeros(), 5);
  EXPECT_TRUE(d.contains(1, 1));
  EXPECT_TRUE(d.contains(2, 2));
}

// Curtis-Powell-Reid groups: no two columns of a group share a row, every column in one group.
void expect_valid_groups(const JacobianPattern& p, const std::vector<std::vector<int>>& groups) {
  std::vector<int> seen(static_cast<size_t>(p.size), 0);
  for (const auto& group : groups) {
    std::vector<int> rows_taken(static_cast<size_t>(p.size), 0);
    for (int j : group) {
      ++seen[j];
      for (int q = p.column_starts[j]; q < p.column_starts[j + 1]; ++q)
        EXPECT_EQ(rows_taken[p.row_indices[q]]++, 0) << "row " << p.row_indices[q] << " twice in a group";
    }
  }
  for (int j = 0; j < p.size; ++j) EXPECT_EQ(seen[j], 1) << "column " << j;
}

TEST(ColumnGroups, KnownPatternsAndRandomOnes) {
  std::vector<std::vector<int>> tridiagonal(6), dense(4), diagonal(5), chain(7);
  for (int i = 0; i < 6; ++i)
    for (int j = std::max(0, i - 1); j <= std::min(5, i + 1); ++j) tridiagonal[i].push_back(j);
  for (auto& row : dense) row = {0, 1, 2, 3};
  for (int i = 0; i < 5; ++i) diagonal[i] = {i};
  for (int i = 0; i < 7; ++i) chain[i] = i == 0 ? std::vector<int>{0} : std::vector<int>{i - 1, i};
  EXPECT_EQ(group_columns(pattern_from_rows(6, tridiagonal)).size(), 3u);
  EXPECT_EQ(group_columns(pattern_from_rows(4, dense)).size(), 4u);
  EXPECT_EQ(group_columns(pattern_from_rows(5, diagonal)).size(), 1u);
  EXPECT_EQ(group_columns(pattern_from_rows(7, chain)).size(), 2u);
  std::mt19937 random(18);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + static_cast<int>(random() % 40);
    std::vector<std::vector<int>> rows(static_cast<size_t>(n));
    for (auto& row : rows)
      for (int k = 0; k < 3; ++k) row.push_back(static_cast<int>(random() % static_cast<unsigned>(n)));
    const JacobianPattern p = pattern_from_rows(n, rows);
    expect_valid_groups(p, group_columns(p));
  }
}

TEST(JacobianPattern, EveryDiagramsFiniteDifferenceEntryIsInThePattern) {
  std::mt19937 random(2026);
  int diagrams = 0, with_states = 0;
  for (const std::string& path : diagram_files()) {
    SCOPED_TRACE(path);
    std::unique_ptr<CompiledDiagram> compiled = compile_file_with_hwio(path);
    Workspace ws = compiled->make_workspace();
    compiled->settle_modes(ws, 0.0);
    for (const std::string& miss : missing_entries(*compiled, ws, 0.0)) ADD_FAILURE() << "at x0: " << miss;
    for (const std::string& problem : check_block_jacobian_patterns(*compiled, ws, 0.0)) ADD_FAILURE() << problem;
    shake_states(ws, random);
    compiled->settle_modes(ws, 0.1);
    for (const std::string& miss : missing_entries(*compiled, ws, 0.1)) ADD_FAILURE() << "shaken: " << miss;
    for (const std::string& problem : check_block_jacobian_patterns(*compiled, ws, 0.1)) ADD_FAILURE() << problem;
    ++diagrams;
    with_states += compiled->num_states() > 0;
  }
  EXPECT_GE(diagrams, 20);
  EXPECT_GE(with_states, 15);
}

// A random diagram of width-2 signals: `states` stateful blocks (integrators, state_space,
// transfer functions on one element) whose outputs feed, through a random layered mix of
// gains, sums, selectors and mux/demux pairs, the inputs of the stateful blocks again.
std::string random_diagram(std::mt19937& random, int states, int mixers) {
  std::ostringstream blocks, wires;
  std::vector<std::string> signals;  // width-2 outputs available so far
  const auto pick = [&] { return signals[random() % signals.size()]; };
  for (int s = 0; s < states; ++s) {
    const std::string name = "s" + std::to_string(s);
    switch (random() % 3) {
      case 0: blocks << "  " << name << ": {type: integrator, x0: [" << 0.1 * s << ", -0.2]}\n"; break;
      case 1:
        blocks << "  " << name << ": {type: state_space, A: [[-1, 0.5], [0, -2]], B: [[1, 0], [0.3, 1]], "
               << "C: [[1, 0], [0, 1]], x0: [0.2, " << 0.1 * s << "]}\n";
        break;
      default:  // a SISO transfer function on element 0, mixed back to width 2
        blocks << "  " << name << "_pick: {type: selector, indices: [1]}\n"
               << "  " << name << "_tf: {type: transfer_function, num: [1, 2], den: [1, 3, 2]}\n"
               << "  " << name << ": {type: mux, widths: [1, 1]}\n"
               << "  " << name << "_zero: {type: constant, value: 0.5}\n";
        wires << "  - " << name << "_pick.out -> " << name << "_tf.in\n"
              << "  - " << name << "_tf.out -> " << name << ".in0\n"
              << "  - " << name << "_zero.out -> " << name << ".in1\n";
        break;
    }
    signals.push_back(name + ".out");
  }
  for (int m = 0; m < mixers; ++m) {
    const std::string name = "m" + std::to_string(m);
    switch (random() % 5) {
      case 0: blocks << "  " << name << ": {type: gain, k: " << 0.5 + m << "}\n"; wires << "  - " << pick() << " -> " << name << ".in\n"; break;
      case 1: blocks << "  " << name << ": {type: gain, k: [[1, 0.5], [0, 2]]}\n"; wires << "  - " << pick() << " -> " << name << ".in\n"; break;
      case 2:
        blocks << "  " << name << ": {type: sum, signs: \"+-\"}\n";
        wires << "  - " << pick() << " -> " << name << ".in0\n  - " << pick() << " -> " << name << ".in1\n";
        break;
      case 3: blocks << "  " << name << ": {type: selector, indices: [1, 0]}\n"; wires << "  - " << pick() << " -> " << name << ".in\n"; break;
      default:  // mux two signals into four elements, demux them back, keep the middle two
        blocks << "  " << name << "_mux: {type: mux, widths: [2, 2]}\n"
               << "  " << name << "_split: {type: demux, widths: [1, 2, 1]}\n"
               << "  " << name << ": {type: gain, k: 1.5}\n";
        wires << "  - " << pick() << " -> " << name << "_mux.in0\n  - " << pick() << " -> " << name << "_mux.in1\n"
              << "  - " << name << "_mux.out -> " << name << "_split.in\n"
              << "  - " << name << "_split.out1 -> " << name << ".in\n";
        break;
    }
    signals.push_back(name + ".out");
  }
  for (int s = 0; s < states; ++s) {
    const std::string name = "s" + std::to_string(s);
    const std::string input = blocks.str().find("  " + name + "_pick:") != std::string::npos ? name + "_pick.in"
                                                                                             : name + ".in";
    wires << "  - " << pick() << " -> " << input << "\n";
  }
  return "rigflow: 1\nname: random_pattern\nblocks:\n" + blocks.str() + "wires:\n" + wires.str();
}

TEST(JacobianPattern, RandomDiagramsFiniteDifferenceEntriesAreInThePattern) {
  std::mt19937 random(18);
  long sparse_entries = 0, dense_entries = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::string yaml = random_diagram(random, 3 + trial % 6, 2 + trial % 9);
    SCOPED_TRACE(yaml);
    std::unique_ptr<CompiledDiagram> compiled = compile_text(yaml, "random_pattern.yaml");
    Workspace ws = compiled->make_workspace();
    shake_states(ws, random);
    for (const std::string& miss : missing_entries(*compiled, ws, 0.0)) ADD_FAILURE() << miss;
    for (const std::string& problem : check_block_jacobian_patterns(*compiled, ws, 0.0)) ADD_FAILURE() << problem;
    sparse_entries += diagram_jacobian_pattern(*compiled).nonzeros();
    dense_entries += static_cast<long>(compiled->num_states()) * compiled->num_states();
  }
  // The pattern is not simply dense: the test would pass trivially then.
  EXPECT_LT(sparse_entries, dense_entries * 3 / 4);
}

// A chain of first-order lags: state i depends on itself and on state i-1, nothing more.
TEST(JacobianPattern, ChainOfLagsIsBidiagonal) {
  std::ostringstream yaml;
  yaml << "rigflow: 1\nname: chain\nblocks:\n  u: {type: step, time: 0}\n";
  for (int i = 0; i < 20; ++i) yaml << "  lag" << i << ": {type: transfer_function, num: [1], den: [0.05, 1]}\n";
  yaml << "wires:\n  - u.out -> lag0.in\n";
  for (int i = 1; i < 20; ++i) yaml << "  - lag" << i - 1 << ".out -> lag" << i << ".in\n";
  const JacobianPattern p = diagram_jacobian_pattern(*compile_text(yaml.str()));
  EXPECT_EQ(p.nonzeros(), 20 + 19);
  EXPECT_EQ(p.lower_bandwidth(), 1);
  EXPECT_EQ(p.upper_bandwidth(), 0);
  EXPECT_EQ(group_columns(p).size(), 2u);
}

// A block that declares its derivative independent of its input, although it is dx/dt = u.
class UnderDeclaredIntegrator : public Block {
 public:
  UnderDeclaredIntegrator() {
    declare_input("in", 1);
    declare_output("out", 1, Feedthrough::kNone);
    declare_continuous_state(Eigen::VectorXd::Zero(1), {"position"});
  }
  std::string type_name() const override { return "under_declared"; }
  void calc_outputs(const Context& c) const override { c.output(0)[0] = c.state()[0]; }
  void calc_derivatives(const Context& c) const override { c.derivative()[0] = c.input(0)[0]; }
  std::optional<BlockJacobianPattern> jacobian_pattern() const override {
    BlockJacobianPattern p;
    p.output_state = {{0, 0}};
    return p;  // derivative_input left out: wrong
  }
};

TEST(JacobianCheck, NamesTheBlockAndTheEntryADeclarationMisses) {
  Diagram diagram;
  auto bad = std::make_unique<UnderDeclaredIntegrator>();
  bad->set_name("culprit");
  diagram.add_block(std::move(bad));
  diagram.connect("culprit", "out", "culprit", "in");  // dx/dt = x: a real entry the declaration drops
  diagram.validate();
  const CompiledDiagram compiled(std::move(diagram));
  Workspace ws = compiled.make_workspace();
  ws.states[0] = 0.7;
  // The self-loop is skipped by the block check (its input is its own output); the diagram's
  // composed pattern misses the entry, which the dense finite differences find.
  const std::vector<std::string> missing = missing_entries(compiled, ws, 0.0);
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_NE(missing[0].find("culprit.position"), std::string::npos) << missing[0];
}

TEST(JacobianCheck, BlockCheckNamesTheBlockAndTheEntry) {
  Diagram diagram;
  auto source = std::make_unique<UnderDeclaredIntegrator>();
  source->set_name("feeder");
  auto bad = std::make_unique<UnderDeclaredIntegrator>();
  bad->set_name("culprit");
  diagram.add_block(std::move(source));
  diagram.add_block(std::move(bad));
  diagram.connect("culprit", "out", "feeder", "in");
  diagram.connect("feeder", "out", "culprit", "in");
  diagram.validate();
  const CompiledDiagram compiled(std::move(diagram));
  Workspace ws = compiled.make_workspace();
  const std::vector<std::string> problems = check_block_jacobian_patterns(compiled, ws, 0.0);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[1], "block 'culprit' (under_declared): d(d position/dt)/d(in[0]) = 1 is missing from its "
                         "declared Jacobian pattern");
}

// Every registered block type's declaration (or the dense default) holds at a point of its
// allocation fixture's run.
TEST(JacobianCheck, EveryRegisteredBlockTypesDeclarationHolds) {
  const BlockRegistry& registry = standard_registry();
  int checked = 0;
  std::set<std::string> analytic;
  for (const Fixture& f : all_fixtures(registry)) {
    SCOPED_TRACE("fixture " + f.label + ": " + block_text(f));
    std::unique_ptr<CompiledDiagram> compiled = compile_text(diagram_text(f, registry, "pattern_"), f.label + ".yaml");
    Workspace ws = compiled->make_workspace();
    for (double t : {0.0, 0.37, 1.1}) {
      compiled->settle_modes(ws, t);
      for (const std::string& problem : check_block_jacobian_patterns(*compiled, ws, t)) ADD_FAILURE() << problem;
      for (const std::string& miss : missing_entries(*compiled, ws, t)) ADD_FAILURE() << miss;
      for (const std::string& problem : check_block_analytic_jacobians(*compiled, ws, t)) ADD_FAILURE() << problem;
    }
    ++checked;
    const int dut = compiled->diagram().block_index("dut");
    if (compiled->diagram().block(dut).has_analytic_jacobian()) analytic.insert(f.type);
  }
  EXPECT_GE(checked, static_cast<int>(registry.types().size()));
  // gain, sum, mux, demux, selector, integrator, state_space, transfer_function, lqr, and the
  // plants tlip and bicycle_linear
  EXPECT_GE(analytic.size(), 11u);
  EXPECT_EQ(analytic.count("tlip"), 1u);
  EXPECT_EQ(analytic.count("bicycle_linear"), 1u);
}

// The chain rule over the wires (framework/analytic_jacobian.h) against the dense finite
// differences of the whole diagram, on random diagrams made only of blocks that know their own.
TEST(AnalyticJacobian, RandomDiagramsMatchFiniteDifferences) {
  std::mt19937 random(7);
  int compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const std::string yaml = random_diagram(random, 3 + trial % 6, 2 + trial % 9);
    SCOPED_TRACE(yaml);
    std::unique_ptr<CompiledDiagram> compiled = compile_text(yaml, "random_pattern.yaml");
    ASSERT_TRUE(AnalyticJacobian::available(*compiled));
    Workspace ws = compiled->make_workspace();
    shake_states(ws, random);
    const JacobianPattern storage = diagram_jacobian_pattern(*compiled).with_diagonal();
    AnalyticJacobian analytic(*compiled, storage);
    compiled->calc_outputs(ws, 0.0);
    std::vector<double> values(static_cast<size_t>(storage.nonzeros()));
    analytic.evaluate(ws, values.data());
    const Eigen::MatrixXd reference = finite_difference_jacobian(*compiled, ws, 0.0);
    Eigen::MatrixXd assembled = Eigen::MatrixXd::Zero(reference.rows(), reference.cols());
    for (int j = 0; j < storage.size; ++j)
      for (int q = storage.column_starts[j]; q < storage.column_starts[j + 1]; ++q)
        assembled(storage.row_indices[q], j) = values[q];
    EXPECT_LT((assembled - reference).cwiseAbs().maxCoeff(), 1e-5 * (1.0 + reference.cwiseAbs().maxCoeff()));
    ++compared;
  }
  EXPECT_EQ(compared, 30);
}

// A block that is not analytic (saturation) makes the diagram fall back to finite differences.
TEST(AnalyticJacobian, OneBlockWithoutItsOwnMeansFiniteDifferences) {
  auto with = compile_text("rigflow: 1\nname: a\nblocks:\n  x: {type: integrator, x0: [1]}\n  k: {type: gain, k: -2}\n"
                           "wires:\n  - x.out -> k.in\n  - k.out -> x.in\n");
  auto without = compile_text("rigflow: 1\nname: b\nblocks:\n  x: {type: integrator, x0: [1]}\n"
                              "  k: {type: expression, inputs: [v], formula: \"-2*v\"}\nwires:\n  - x.out -> k.v\n"
                              "  - k.out -> x.in\n");
  EXPECT_TRUE(AnalyticJacobian::available(*with));
  EXPECT_FALSE(AnalyticJacobian::available(*without));
}

}  // namespace jacobian_pattern_test
}  // namespace rigflow::testing
