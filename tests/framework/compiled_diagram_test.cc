// CompiledDiagram (framework/compiled_diagram.*): the schedule computes a block only after
// every block it reads directly, the ports' offsets tile the signal buffer, every input reads
// its source's elements, and settle_modes reaches the fixed point of a chain of modes or
// reports modes that never settle.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/error.h"
#include "tests/framework/framework_test_blocks.h"

namespace rigflow::testing {
namespace {

int position(const std::vector<int>& order, int block) {
  return static_cast<int>(std::find(order.begin(), order.end(), block) - order.begin());
}

TEST(CompiledDiagram, EvaluationOrderPutsEveryDirectSourceFirst) {
  // Added in reverse: a chain d <- c <- b <- a of feedthrough blocks, and a hold that reads d
  // but whose output (its state) needs nothing computed first, feeding e.
  Diagram diagram;
  add(diagram, "e", std::make_unique<PassThrough>());
  add(diagram, "hold", std::make_unique<Hold>());
  add(diagram, "d", std::make_unique<PassThrough>());
  add(diagram, "c", std::make_unique<PassThrough>());
  add(diagram, "b", std::make_unique<PassThrough>());
  add(diagram, "a", std::make_unique<CountingSource>(1));
  diagram.connect("a", "out", "b", "in");
  diagram.connect("b", "out", "c", "in");
  diagram.connect("c", "out", "d", "in");
  diagram.connect("d", "out", "hold", "in");
  diagram.connect("hold", "out", "e", "in");
  diagram.validate();
  const CompiledDiagram compiled(std::move(diagram));
  const Diagram& d = compiled.diagram();
  const std::vector<int>& order = compiled.evaluation_order();
  ASSERT_EQ(static_cast<int>(order.size()), d.num_blocks());
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int b = 0; b < d.num_blocks(); ++b) EXPECT_EQ(sorted[b], b) << "every block exactly once";
  for (const char* name : {"b", "c", "d"}) {
    const int block = d.block_index(name);
    EXPECT_LT(position(order, d.source(block, 0).block), position(order, block)) << name;
  }
  EXPECT_LT(position(order, d.block_index("a")), position(order, d.block_index("d")));
  EXPECT_LT(position(order, d.block_index("hold")), position(order, d.block_index("e")));
}

TEST(CompiledDiagram, EvaluatingInOrderGivesEveryBlockItsSourcesCurrentValues) {
  // The same chain: one pass of calc_outputs must carry the source's values to the end.
  Diagram diagram;
  add(diagram, "last", std::make_unique<PassThrough>());
  add(diagram, "middle", std::make_unique<PassThrough>());
  add(diagram, "source", std::make_unique<CountingSource>(3));
  diagram.connect("source", "out", "middle", "in");
  diagram.connect("middle", "out", "last", "in", 1, 2);  // elements [1:3]: values 2, 3
  diagram.validate();
  const CompiledDiagram compiled(std::move(diagram));
  Workspace ws = compiled.make_workspace();
  compiled.calc_outputs(ws, 0.0);
  const int last = compiled.diagram().block_index("last");
  const int at = compiled.output_offset(last, 0);
  EXPECT_EQ(ws.signals[at], 2.0);
  EXPECT_EQ(ws.signals[at + 1], 3.0);
}

TEST(CompiledDiagram, OutputOffsetsTileTheSignalBufferAndInputsReadTheirSources) {
  Diagram diagram;
  add(diagram, "wide", std::make_unique<CountingSource>(4));
  add(diagram, "narrow", std::make_unique<CountingSource>(1));
  add(diagram, "part", std::make_unique<PassThrough>());
  add(diagram, "whole", std::make_unique<PassThrough>());
  add(diagram, "hold", std::make_unique<Hold>());
  diagram.connect("wide", "out", "part", "in", 2, 2);
  diagram.connect("wide", "out", "whole", "in");
  diagram.connect("narrow", "out", "hold", "in");
  diagram.validate();
  const CompiledDiagram compiled(std::move(diagram));
  const Diagram& d = compiled.diagram();
  // Every output port's [offset, offset + width), sorted: no gap, no overlap, all of the buffer.
  std::vector<std::pair<int, int>> ranges;
  int total = 0;
  for (int b = 0; b < d.num_blocks(); ++b)
    for (std::size_t p = 0; p < d.block(b).outputs().size(); ++p) {
      const int width = d.block(b).outputs()[p].width;
      ranges.push_back({compiled.output_offset(b, static_cast<int>(p)), width});
      total += width;
    }
  EXPECT_EQ(total, 4 + 1 + 2 + 4 + 1);
  EXPECT_EQ(compiled.num_signals(), total);
  std::sort(ranges.begin(), ranges.end());
  int next = 0;
  for (const auto& [offset, width] : ranges) {
    EXPECT_EQ(offset, next) << "a gap or an overlap at " << offset;
    next = offset + width;
  }
  EXPECT_EQ(next, compiled.num_signals());
  // Each input points at the elements of its source it was wired to.
  for (int b = 0; b < d.num_blocks(); ++b)
    for (std::size_t i = 0; i < d.block(b).inputs().size(); ++i) {
      const SignalSource& s = d.source(b, static_cast<int>(i));
      EXPECT_EQ(compiled.layout(b).input_offsets[i], compiled.output_offset(s.block, s.port) + s.offset)
          << d.block(b).name();
    }
  EXPECT_EQ(compiled.layout(d.block_index("part")).input_offsets[0], compiled.output_offset(d.block_index("wide"), 0) + 2);
}

TEST(CompiledDiagram, SettleModesRunsAChainOfModesToItsFixedPoint) {
  // source (1) -> c1 -> c2 -> c3 -> c4, each out = +1 when its input is above 0 and -1 before
  // its mode says so. From all modes 0 each pass can switch only the next comparator, so the
  // fixed point (every mode 1, every output +1) takes four passes.
  Diagram diagram;
  add(diagram, "source", std::make_unique<CountingSource>(1));
  const char* names[] = {"c1", "c2", "c3", "c4"};
  std::string from = "source";
  for (const char* name : names) {
    add(diagram, name, std::make_unique<Comparator>(-1, 1, true));
    diagram.connect(from, "out", name, "in");
    from = name;
  }
  diagram.validate();
  const CompiledDiagram compiled(std::move(diagram));
  ASSERT_EQ(compiled.num_modes(), 4);
  Workspace ws = compiled.make_workspace();
  for (int m = 0; m < 4; ++m) EXPECT_EQ(ws.modes[m], 0);
  EXPECT_TRUE(compiled.settle_modes(ws, 0.0));
  const Diagram& d = compiled.diagram();
  for (const char* name : names) {
    const int b = d.block_index(name);
    EXPECT_EQ(ws.modes[compiled.layout(b).mode_offset], 1) << name;
    EXPECT_EQ(ws.signals[compiled.output_offset(b, 0)], 1.0) << name << "'s output is from its settled mode";
  }
  EXPECT_FALSE(compiled.settle_modes(ws, 0.0)) << "already settled: nothing changes";
}

TEST(CompiledDiagram, ModesThatSwitchEachOtherForeverAreReported) {
  // An inverter reading its own output (no direct feedthrough: the output follows the mode):
  // mode 0 gives +1, which sets mode 1, which gives -1, which sets mode 0, ...
  Diagram diagram;
  add(diagram, "inverter", std::make_unique<Comparator>(1, -1, false));
  diagram.connect("inverter", "out", "inverter", "in");
  diagram.validate();
  const CompiledDiagram compiled(std::move(diagram));
  Workspace ws = compiled.make_workspace();
  try {
    compiled.settle_modes(ws, 0.5);
    FAIL() << "the modes were said to settle";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("modes do not settle at t = 0.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigflow::testing
