// Replaced blocks in the real-time executor: the IO (a rig link) writes a replaced block's
// outputs each tick, and nothing the executor does afterwards may recompute them. In
// particular a discrete block's sample hit settles the modes (CompiledDiagram::settle_modes
// evaluates every continuous block), which once overwrote the link's value with the replaced
// block's own output. Also: start() after a successful preflight() runs no second pre-flight.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <vector>

#include "framework/loader.h"
#include "framework/realtime/realtime_executor.h"
#include "tests/realtime/test_blocks.h"

namespace rigflow::testing {
namespace replaced_block {

using realtime::RealtimeExecutor;
using realtime::RealtimeIo;
using realtime::RealtimeOptions;

constexpr double kPeriod = 0.001;

// `command` stands for the host's command as the emulator sees it: a constant 0 offline, replaced
// on the rig. A sample-and-hold at 4 periods gives the diagram a discrete rate; the gain and the
// saturation (a moded block) are continuous and read the replaced output.
const char* kDiagram =
    "rigflow: 1\nname: replaced_command\nblocks:\n"
    "  command: {type: constant, value: 0}\n"
    "  hold: {type: sample_hold, period: 0.004}\n"
    "  twice: {type: gain, k: 2}\n"
    "  clip: {type: saturation, lower: -5, upper: 5}\n"
    "wires: [command.out -> hold.in, command.out -> twice.in, command.out -> clip.in]\n";

int block_index(const CompiledDiagram& compiled, const std::string& name) {
  for (int b = 0; b < compiled.diagram().num_blocks(); ++b)
    if (compiled.diagram().block(b).name() == name) return b;
  return -1;
}

// A fake rig link: each tick it writes a new value into the replaced output (as HostLink writes
// a sensor channel) and, when the tick's outputs are final, records what the diagram holds.
class FakeRigLink : public RealtimeIo {
 public:
  explicit FakeRigLink(const CompiledDiagram& compiled) {
    command_ = compiled.output_offset(block_index(compiled, "command"), 0);
    hold_ = compiled.output_offset(block_index(compiled, "hold"), 0);
    twice_ = compiled.output_offset(block_index(compiled, "twice"), 0);
    clip_ = compiled.output_offset(block_index(compiled, "clip"), 0);
  }
  void bind(Workspace& workspace) override { ws_ = &workspace; }
  // The link's value on a tick: never 0 (the constant's value), above the clip limit on odd ticks.
  static double value(std::int64_t tick) { return tick % 2 ? 6.0 + 0.25 * tick : -1.5 - 0.125 * tick; }
  bool read_inputs(std::int64_t tick, double) override {
    ws_->signals[command_] = value(tick);
    return true;
  }
  bool write_outputs(std::int64_t tick, double) override {
    const double* s = ws_->signals.data();
    seen.push_back({tick, s[command_], s[hold_], s[twice_], s[clip_]});
    return true;
  }
  void write_safe_outputs() override {}
  struct Seen {
    std::int64_t tick;
    double command, hold, twice, clip;
  };
  std::vector<Seen> seen;

 private:
  Workspace* ws_ = nullptr;
  int command_ = 0, hold_ = 0, twice_ = 0, clip_ = 0;
};

RealtimeOptions replaced_options() {
  RealtimeOptions options;
  options.period = kPeriod;
  options.warn = [](const std::string&) {};
  return options;
}

// kDiagram compiled with `command` replaced (the rig link writes it).
std::unique_ptr<CompiledDiagram> compile_replaced() {
  static const BlockRegistry registry = realtime_test_registry();
  Diagram diagram = build_diagram(load_diagram_text(kDiagram, "test.yaml"), registry);
  CompileOptions options;
  options.replaced_blocks = {diagram.block_index("command")};
  return std::make_unique<CompiledDiagram>(std::move(diagram), options);
}

TEST(RealtimeReplacedBlock, KeepsTheLinksValueThroughSampleHits) {
  auto compiled = compile_replaced();
  ASSERT_EQ(compiled->sample_times().size(), 1u);  // the hold's rate: there are sample hits
  FakeRigLink link(*compiled);
  RealtimeExecutor executor(*compiled, replaced_options(), &link);
  executor.begin_offline();  // the loop's tick code, run now, without waiting
  for (std::int64_t tick = 0; tick < 40; ++tick) ASSERT_TRUE(executor.offline_tick(tick));
  ASSERT_EQ(link.seen.size(), 40u);
  int hits = 0;
  for (const auto& seen : link.seen) {
    const double value = FakeRigLink::value(seen.tick);
    const bool hit = seen.tick % 4 == 0;
    hits += hit;
    EXPECT_EQ(seen.command, value) << "tick " << seen.tick << (hit ? " (a sample hit)" : "");
    EXPECT_EQ(seen.twice, 2 * value) << "tick " << seen.tick;
    // The hold's output, computed at the last hit (at or before this tick), is its state from
    // the hit before that one, which took the link's value then.
    const std::int64_t previous_hit = seen.tick / 4 * 4 - 4;
    EXPECT_EQ(seen.hold, previous_hit < 0 ? 0.0 : FakeRigLink::value(previous_hit)) << "tick " << seen.tick;
    // At a hit the modes are settled from the link's value: the saturation clips that value.
    if (hit) {
      EXPECT_EQ(seen.clip, std::clamp(value, -5.0, 5.0)) << "tick " << seen.tick;
    }
  }
  EXPECT_EQ(hits, 10);
}

// Counts its output calculations, so a test can tell whether a pre-flight ran.
std::atomic<long> counted_calls{0};
class Counted : public Block {
 public:
  Counted() {
    declare_input("in", 1);
    declare_output("out", 1, Feedthrough::kAll);
  }
  std::string type_name() const override { return "counted"; }
  void calc_outputs(const Context& context) const override {
    counted_calls.fetch_add(1, std::memory_order_relaxed);
    context.output(0)[0] = context.input(0)[0];
  }
};

std::unique_ptr<CompiledDiagram> counted_diagram() {
  static const BlockRegistry registry = [] {
    BlockRegistry r = realtime_test_registry();
    r.add({"counted", "test", "counts calls", {{"in", "1", ""}}, {{"out", "1", ""}}, {}, ""},
          [](const BlockParameters&) { return std::make_unique<Counted>(); });
    return r;
  }();
  const char* yaml =
      "rigflow: 1\nname: counted\nblocks:\n"
      "  u: {type: constant, value: 1}\n"
      "  c: {type: counted}\n"
      "wires: [u.out -> c.in]\n";
  return std::make_unique<CompiledDiagram>(build_diagram(load_diagram_text(yaml, "test.yaml"), registry));
}

// Calls of the counted block made before the loop's first tick, by start() alone.
long calls_inside_start(bool preflight_first) {
  auto compiled = counted_diagram();
  RealtimeOptions options;
  options.period = 0.002;
  options.duration = 0.01;
  options.realtime_priority = false;
  options.warn = [](const std::string&) {};
  RealtimeExecutor executor(*compiled, options);
  if (preflight_first) executor.preflight();
  const long before = counted_calls.load();
  std::atomic<long> at_first_tick{-1};
  realtime::LoopHooks hooks;
  hooks.loop_begin = [&] { at_first_tick.store(counted_calls.load()); };
  executor.start(hooks);
  executor.wait();
  return at_first_tick.load() - before;
}

TEST(RealtimeExecutorStart, RunsThePreflightOnlyIfTheCallerHasNot) {
  const int preflight_ticks = RealtimeOptions{}.preflight_ticks;
  // Without a pre-flight of its own the caller gets one from start(): three replays of its ticks.
  EXPECT_GE(calls_inside_start(false), 3L * preflight_ticks);
  // After preflight() (rigflow rt runs it before waiting for the rig), start() computes nothing
  // more than the reset before its first tick.
  EXPECT_LT(calls_inside_start(true), 10L);
}

}  // namespace replaced_block
}  // namespace rigflow::testing
