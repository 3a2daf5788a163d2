// CompileOptions::replaced_blocks: a block the hardware stands in for keeps its place in the
// signal buffer but joins no schedule. Nothing evaluates it, so a value written into its output
// stays; its derivatives stay 0 (its states frozen); its modes and zero crossings never change.
#include <gtest/gtest.h>

#include <stdexcept>

#include "blocks/standard_blocks.h"
#include "framework/compiled_diagram.h"
#include "framework/fixed_step.h"
#include "framework/loader.h"

namespace rigflow::testing {
namespace {

// A limited integrator fed by a constant 1: evaluated, it would climb, hit its limit and switch mode.
Diagram limited_integrator() {
  static const BlockRegistry registry = [] {
    BlockRegistry r;
    register_standard_blocks(r);
    return r;
  }();
  return build_diagram(load_diagram_text("rigflow: 1\nname: replaced\nblocks:\n"
                                         "  push: {type: constant, value: 1}\n"
                                         "  y: {type: integrator, x0: 0.05, lower: -0.1, upper: 0.1}\n"
                                         "  twice: {type: gain, k: 2}\n"
                                         "wires: [push.out -> y.in, y.out -> twice.in]\n",
                                         "replaced.yaml"),
                       registry);
}

TEST(CompileOptions, AReplacedBlockIsNeverEvaluated) {
  Diagram diagram = limited_integrator();
  const int y = diagram.block_index("y");
  CompileOptions options;
  options.replaced_blocks = {y};
  const CompiledDiagram compiled(std::move(diagram), options);
  EXPECT_TRUE(compiled.replaced(y));
  EXPECT_FALSE(compiled.replaced(compiled.diagram().block_index("twice")));
  Workspace ws = compiled.make_workspace();
  const int out = compiled.output_offset(y, 0);
  const int twice = compiled.output_offset(compiled.diagram().block_index("twice"), 0);
  FixedStepIntegrator integrator(compiled, FixedStepMethod::kRk4);
  StepEndCrossings crossings(compiled);
  compiled.settle_modes(ws, 0.0);
  crossings.remember(ws, 0.0);
  for (int k = 0; k < 300; ++k) {  // 0.3 s: evaluated, y would reach its limit at 0.05 s
    const double t = 0.001 * k;
    ws.signals[out] = 0.5 * t;  // what an IO would write
    integrator.step(ws, t, 0.001);
    compiled.calc_outputs(ws, t + 0.001);
    EXPECT_EQ(crossings.fire(ws, t + 0.001), 0);
    EXPECT_EQ(ws.signals[out], 0.5 * t) << "the replaced output was recomputed";
    EXPECT_EQ(ws.signals[twice], t) << "the block downstream reads the written value";
    EXPECT_EQ(ws.derivatives[0], 0.0);
    EXPECT_EQ(ws.states[0], 0.05) << "the replaced state moved";
    EXPECT_EQ(ws.modes[0], 0);
  }
}

TEST(CompileOptions, AnIndexOutOfRangeIsRefused) {
  CompileOptions options;
  options.replaced_blocks = {7};
  EXPECT_THROW(CompiledDiagram(limited_integrator(), options), std::invalid_argument);
}

}  // namespace
}  // namespace rigflow::testing
