// Proves that evaluating a compiled diagram allocates nothing once it is initialised.
//
// This test binary replaces the global allocation functions: every operator new / new[] (plain,
// nothrow, aligned) and also malloc, calloc, realloc and the aligned C allocators, because Eigen
// allocates its temporaries with malloc, not with operator new. While `counting` is set every
// call is counted. Each registered block type is put in a small diagram of its own (its inputs
// fed by sine waves), so a failure names the block and the evaluation function that allocated.
// Every block type in the standard registry must be covered: a new type that cannot be built
// from its documented defaults needs an entry in fixtures() below.
#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <map>
#include <new>
#include <set>
#include <sstream>

#include "framework/fixed_step.h"
#include "framework/values.h"
#include "tests/support/test_support.h"

// --- counting allocation functions ---

extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void __libc_free(void* pointer);
}

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

void note_allocation() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}

void* allocate(size_t size) {
  note_allocation();
  void* pointer = __libc_malloc(size == 0 ? 1 : size);
  if (!pointer) throw std::bad_alloc();
  return pointer;
}

void* allocate_aligned(size_t size, std::align_val_t alignment) {
  note_allocation();
  void* pointer = __libc_memalign(static_cast<size_t>(alignment), size == 0 ? 1 : size);
  if (!pointer) throw std::bad_alloc();
  return pointer;
}
}  // namespace

extern "C" {
void* malloc(size_t size) noexcept {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) noexcept {
  note_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, size_t size) noexcept {
  note_allocation();
  return __libc_realloc(pointer, size);
}
void* memalign(size_t alignment, size_t size) noexcept {
  note_allocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) noexcept {
  note_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) noexcept {
  note_allocation();
  void* pointer = __libc_memalign(alignment, size);
  if (!pointer) return ENOMEM;
  *out = pointer;
  return 0;
}
void free(void* pointer) noexcept { __libc_free(pointer); }
}

void* operator new(size_t size) { return allocate(size); }
void* operator new[](size_t size) { return allocate(size); }
void* operator new(size_t size, const std::nothrow_t&) noexcept {
  note_allocation();
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new[](size_t size, const std::nothrow_t&) noexcept {
  note_allocation();
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new(size_t size, std::align_val_t alignment) { return allocate_aligned(size, alignment); }
void* operator new[](size_t size, std::align_val_t alignment) { return allocate_aligned(size, alignment); }
void operator delete(void* pointer) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer) noexcept { __libc_free(pointer); }
void operator delete(void* pointer, size_t) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer, size_t) noexcept { __libc_free(pointer); }
void operator delete(void* pointer, std::align_val_t) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer, std::align_val_t) noexcept { __libc_free(pointer); }
void operator delete(void* pointer, size_t, std::align_val_t) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer, size_t, std::align_val_t) noexcept { __libc_free(pointer); }

namespace rigflow::testing {
namespace {

// Counts the allocations made while it is alive.
class AllocationCount {
 public:
  AllocationCount() : start_(allocations.load()) { counting = true; }
  ~AllocationCount() { counting = false; }
  long so_far() const { return allocations.load() - start_; }

 private:
  long start_;
};

// Escapes a pointer so the compiler cannot elide the allocation that produced it.
void* volatile escaped = nullptr;

TEST(AllocationCounter, CountsOperatorNewMallocAndEigenTemporaries) {
  long counted_new = 0, counted_malloc = 0, counted_eigen = 0, counted_in_library = 0, outside = 0;
  {
    AllocationCount count;
    int* value = new int(42);
    escaped = value;
    counted_new = count.so_far();
    delete value;
  }
  {
    AllocationCount count;
    escaped = std::malloc(64);
    counted_malloc = count.so_far();
    std::free(escaped);
  }
  {
    Eigen::VectorXd a = Eigen::VectorXd::Random(50);
    AllocationCount count;
    Eigen::VectorXd b = 2.0 * a;  // a fresh dynamic vector: one heap allocation
    escaped = b.data();
    counted_eigen = count.so_far();
  }
  {
    // The framework is a shared library: its own allocations (here the vector read_vector builds
    // in values.cc) must reach these functions too, which the dynamic linker binds in its place.
    const YAML::Node node = YAML::Load("[1, 2, 3]");
    const Scope scope;
    AllocationCount count;
    const Eigen::VectorXd read = read_vector(node, scope, "test.yaml");
    escaped = const_cast<double*>(read.data());
    counted_in_library = count.so_far();
  }
  {
    const long before = allocations.load();
    escaped = new double(1.0);  // counting is off: must not be counted
    outside = allocations.load() - before;
    delete static_cast<double*>(escaped);
  }
  EXPECT_EQ(counted_new, 1);
  EXPECT_EQ(counted_malloc, 1);
  EXPECT_GE(counted_eigen, 1);
  EXPECT_GE(counted_in_library, 1);
  EXPECT_EQ(outside, 0);
}

// A block type under test: its parameters (YAML flow-mapping contents) and the width given to
// its inherited-width inputs.
struct Fixture {
  std::string label;
  std::string type;
  std::string parameters;
  int inherited_width = 1;
  std::string extra_blocks{};  // YAML lines for blocks the block under test needs (a plant it designs for)
  std::string extra_wires{};
};

// Parameters for the block types that need some (or need exercising beyond their defaults).
// Types not listed here are built from their documented defaults.
const std::vector<Fixture>& fixtures() {
  static const std::vector<Fixture> list = {
      {"constant", "constant", "value: [1, 2]"},
      {"step", "step", "time: 0.3, before: -1, after: 2"},
      // Periods short enough that the run crosses several edges and wraps.
      {"pulse", "pulse", "period: 0.05, width: 0.02, delay: 0.01"},
      {"square", "square", "frequency: 20"},
      {"derivative_discrete", "derivative", "period: 0.01", 2},
      // A horizon of a few steps, so that recording also drops entries.
      {"transport_delay", "transport_delay", "delay: 0.03, max_delay: 0.05, buffer_size: 16", 2},
      {"noise", "noise", "power: [0.1, 0.2], period: 0.01, seed: 3"},
      {"repeating_sequence", "repeating_sequence", "times: [0, 0.03, 0.07], values: [0, 1, -1]"},
      // Sample times within the run (0 to 2 s), and past its last one.
      {"from_file", "from_file", "file: " + source_path("tests/blocks/sources/data/samples.csv")},
      {"from_file_nearest", "from_file",
       "file: " + source_path("tests/blocks/sources/data/samples.csv") + ", interpolation: nearest, outside: zero"},
      {"gain_scalar", "gain", "k: 2.5", 3},
      {"gain_matrix", "gain", "k: [[1, 2], [3, 4], [5, 6]]"},
      {"sum", "sum", "signs: \"+-+\"", 2},
      {"integrator", "integrator", "x0: [0, 0.01]"},
      // The drive swings the state into both limits within the run.
      {"integrator_limited", "integrator", "x0: [0, 0.01], lower: -0.02, upper: 0.03"},
      {"saturation", "saturation", "lower: -0.5, upper: 0.4", 2},
      {"dead_zone", "dead_zone", "start: -0.2, end: 0.3", 2},
      {"lookup_table_1d", "lookup_table", "breakpoints: [-0.2, 0, 0.3], table: [1, -1, 2]", 2},
      {"lookup_table_2d", "lookup_table",
       "row_breakpoints: [-0.2, 0.3], column_breakpoints: [-0.1, 0, 0.2], table: [[1, 2, 3], [4, 5, 6]], "
       "interpolation: nearest"},
      {"relay", "relay", "on_point: 0.1, off_point: -0.1, on_value: 2, off_value: -2", 2},
      // The drives swing faster than these limits and wider than this band within the run.
      {"rate_limiter", "rate_limiter", "rising: 0.5, falling: -0.8, time_constant: 0.01", 2},
      {"backlash", "backlash", "width: 0.2, time_constant: 0.01", 2},
      {"friction", "friction", "coulomb: 0.1, static: 0.15, viscous: 0.05"},
      {"selector", "selector", "indices: [2, 0]", 3},
      // The drives (amplitude 0.3 about 0.05) cross these thresholds and levels within the run.
      {"quantizer", "quantizer", "interval: 0.1, mode: floor", 2},
      {"min_max", "min_max", "function: max", 3},
      {"min_max_inputs", "min_max", "function: min, inputs: 3", 2},
      {"sign", "sign", "", 2},
      {"relational", "relational", "operator: \"<=\"", 2},
      {"relational_threshold", "relational", "operator: \">\", threshold: 0.1", 2},
      {"logic", "logic", "operator: xor, inputs: 3", 2},
      {"switch", "switch", "criterion: \">\", threshold: 0.1", 2},
      {"multiport_switch", "multiport_switch", "inputs: 3", 2},
      {"expression", "expression", "inputs: [x, v], formula: \"-2*x - 0.5*v + sin(x)\""},
      {"state_space", "state_space", "A: [[0, 1], [-4, -0.5]], B: [[0], [1]], C: [[1, 0]], D: [[0.1]]"},
      {"transfer_function", "transfer_function", "num: [1, 3], den: [1, 2, 5]"},
      {"discrete_state_space", "discrete_state_space",
       "A: [[0.9, 0.1], [0, 0.8]], B: [[0], [1]], C: [[1, 1]], D: [[0.5]], period: 0.02"},
      {"unit_delay", "unit_delay", "x0: [0, 0], period: 0.02"},
      {"low_pass", "low_pass", "cutoff: 5, order: 3"},
      {"low_pass_discrete", "low_pass", "cutoff: 5, order: 4, period: 0.01"},
      {"high_pass", "high_pass", "cutoff: 2, order: 2, period: 0.01"},
      {"notch", "notch", "frequency: 3, quality: 4"},
      {"discrete_transfer_function", "discrete_transfer_function", "num: [0.5, 0.2], den: [1, -0.6, 0.1], period: 0.02"},
      {"discrete_transfer_function_sos", "discrete_transfer_function",
       "sos: [[1, 2, 1, 1, -0.5, 0.2], [1, 0, -1, 1, 0.1, 0.3]], period: 0.02"},
      {"zero_order_hold", "zero_order_hold", "period: 0.05, offset: 0.01", 2},
      {"lqr", "lqr", "A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [[1, 0], [0, 1]], R: [[1]]"},
      {"dlqr", "dlqr", "period: 0.05, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [[1, 0], [0, 1]], R: [[1]], "
       "N: [[0.1], [0]]"},
      {"luenberger_observer", "luenberger_observer",
       "A: [[0, 1], [-2, -3]], B: [[0], [1]], C: [[1, 0]], D: [[0.1]], poles: [[-4, 1]]"},
      {"luenberger_observer_discrete", "luenberger_observer",
       "period: 0.02, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0]], L: [[0.5], [2]]"},
      {"kalman_filter", "kalman_filter",
       "period: 0.02, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0]], D: [[0.1]], Qn: [1e-3, 1e-2], Rn: 0.1"},
      {"kalman_filter_time_varying", "kalman_filter",
       "period: 0.02, Ad: [[1, 0.02, 0], [0, 1, 0.02], [0, 0, 0.9]], Bd: [[0], [0], [0.02]], "
       "C: [[1, 0, 0], [0, 0, 1]], Qn: [1e-3, 1e-2, 1e-2], Rn: [0.1, 0.2], N: [[0.001, 0], [0, 0], [0, 0.001]], "
       "gain: time_varying, P0: [1, 1, 1]"},
      // The plant route: the model and gains are workspace parameters set by the design stage.
      {"kalman_filter_plant", "kalman_filter", "period: 0.02, plant: plant, C: [[1, 0]], Qn: [1e-3, 1e-2], Rn: 0.1, u_op: [0]", 1,
       "  plant: {type: state_space, A: [[0, 1], [-2, -1]], B: [[0], [1]], C: [[1, 0]]}\n  zero: {type: constant, value: 0}\n",
       "  - zero.out -> plant.in\n"},
      {"kalman_filter_plant_time_varying", "kalman_filter",
       "period: 0.02, plant: plant, C: [[1, 0]], Qn: [1e-3, 1e-2], Rn: 0.1, u_op: [0], gain: time_varying, P0: [1, 1]", 1,
       "  plant: {type: state_space, A: [[0, 1], [-2, -1]], B: [[0], [1]], C: [[1, 0]]}\n  zero: {type: constant, value: 0}\n",
       "  - zero.out -> plant.in\n"},
      {"luenberger_observer_plant", "luenberger_observer", "plant: plant, C: [[1, 0]], poles: [-3, -4], u_op: [0.1]", 1,
       "  plant: {type: state_space, A: [[0, 1], [-2, -1]], B: [[0], [1]], C: [[1, 0]]}\n  zero: {type: constant, value: 0}\n",
       "  - zero.out -> plant.in\n"},
      {"lookup_table_vector", "lookup_table", "breakpoints: [-0.2, 0, 0.3], table: [[1, 2], [-1, 0], [2, 5]]"},
      {"lookup_table_rows_from", "lookup_table", "breakpoints: [-0.2, 0.3], rows_from: [k1, k2], width: 2", 1,
       "  x: {type: constant, value: [0, 0]}\n"
       "  k1: {type: lqr, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [1, 0], R: 1}\n"
       "  k2: {type: lqr, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [4, 0], R: 1}\n",
       "  - x.out -> k1.x\n  - x.out -> k2.x\n"},
      {"variable_state_feedback", "variable_state_feedback", "x0: [0.1, 0]", 4},
      {"product", "product", "ops: \"*/\"", 2},
      {"bumpless_transfer", "bumpless_transfer", "time_constant: 0.1"},
      {"pid_limited", "pid", "Kp: 2, Ki: 5, Kd: 0.1, lower: -0.2, upper: 0.3, anti_windup: clamping, tracking: true"},
      {"pid_discrete", "pid",
       "Kp: 2, Ki: 5, Kd: 0.1, period: 0.01, integrator_method: tustin, filter_method: backward_euler, lower: -0.2, "
       "upper: 0.3, anti_windup: back_calculation"},
      {"scope", "scope", "file: allocation.png"},
      {"switch_supervisor", "switch_supervisor",
       "inputs: {y: [a, b]}, expressions: {e: \"a*a + b\"}, modes: [calm, busy], "
       "transitions: [{from: calm, to: busy, guard: \"e > 0.1\", hysteresis: 0.01}, "
       "{from: busy, to: calm, guard: \"e < 0.05 or t > 1.5\"}], "
       "commands: {calm: u_calm, busy: u_busy}, dwell: 0.05"},
      {"bicycle_turn_lqr", "bicycle_turn_lqr", "plant: bike, speed: 5, design: straight", 1,
       "  bike: {type: bicycle_whipple}\n  zero: {type: constant, value: 0}\n",
       "  - zero.out -> bike.lean_torque\n  - zero.out -> bike.steer_torque\n  - zero.out -> bike.drive_torque\n"},
  };
  return list;
}

// Fixtures for every registered type: the listed ones, then defaults for the others.
std::vector<Fixture> all_fixtures(const BlockRegistry& registry) {
  std::vector<Fixture> result = fixtures();
  for (const std::string& type : registry.types()) {
    bool listed = false;
    for (const Fixture& f : fixtures()) listed = listed || f.type == type;
    if (!listed) result.push_back({type + "_defaults", type, ""});
  }
  return result;
}

std::string block_text(const Fixture& f) {
  return "{type: " + f.type + (f.parameters.empty() ? "" : ", " + f.parameters) + "}";
}

// A diagram holding the block under test, `dut`, with every input fed by a sine wave (spread
// over the input's width by a gain column).
std::string diagram_text(const Fixture& f, const BlockRegistry& registry) {
  const YAML::Node node = YAML::Load(block_text(f));
  const Scope scope;
  const BlockParameters parameters(node, "allocation_test", scope, registry.doc(f.type), "dut");
  const std::unique_ptr<Block> probe = registry.factory(f.type)(parameters);
  std::ostringstream yaml;
  yaml << "rigflow: 1\nname: allocation_" << f.label << "\nblocks:\n  dut: " << block_text(f) << "\n"
       << f.extra_blocks;
  std::ostringstream wires;
  wires << f.extra_wires;
  for (size_t i = 0; i < probe->inputs().size(); ++i) {
    const PortDeclaration& port = probe->inputs()[i];
    const int width = port.width == kInheritedWidth ? f.inherited_width : port.width;
    yaml << "  drive" << i << ": {type: sine, amplitude: 0.3, frequency: " << 0.7 + 0.13 * static_cast<double>(i)
         << ", bias: 0.05}\n";
    if (width == 1) {
      wires << "  - drive" << i << ".out -> dut." << port.name << "\n";
      continue;
    }
    yaml << "  spread" << i << ": {type: gain, k: [";
    for (int w = 0; w < width; ++w) yaml << (w ? ", " : "") << "[" << 1.0 - 0.3 * w << "]";
    yaml << "]}\n";
    wires << "  - drive" << i << ".out -> spread" << i << ".in\n";
    wires << "  - spread" << i << ".out -> dut." << port.name << "\n";
  }
  yaml << "wires:" << (wires.str().empty() ? " []\n" : "\n" + wires.str());
  return yaml.str();
}

// Allocations made by each evaluation function while simulating 200 fixed steps by hand.
std::map<std::string, long> count_allocations(const CompiledDiagram& compiled) {
  Workspace ws = compiled.make_workspace();
  FixedStepIntegrator integrator(compiled, FixedStepMethod::kRk4);
  StepEndCrossings crossings(compiled);
  std::vector<unsigned char> all_hits(compiled.sample_times().size(), 1);
  compiled.settle_modes(ws, 0.0);
  std::map<std::string, long> counts = {{"calc_outputs", 0},   {"calc_derivatives", 0},
                                        {"calc_zero_crossings", 0}, {"update_discrete_states", 0},
                                        {"settle_modes", 0},    {"FixedStepIntegrator::step", 0},
                                        {"calc_outputs_at_hits", 0}, {"StepEndCrossings", 0},
                                        {"accept_step", 0}};
  auto measure = [&counts](const char* name, auto&& call) {
    AllocationCount count;
    call();
    counts[name] += count.so_far();
  };
  const double h = 0.01;
  for (int k = 0; k < 200; ++k) {
    const double t = k * h;
    measure("calc_outputs", [&] { compiled.calc_outputs(ws, t); });
    measure("calc_derivatives", [&] { compiled.calc_derivatives(ws, t); });
    measure("calc_zero_crossings", [&] { compiled.calc_zero_crossings(ws, t); });
    measure("update_discrete_states", [&] { compiled.update_discrete_states(ws, all_hits.data()); });
    measure("FixedStepIntegrator::step", [&] { integrator.step(ws, t, h); });
    measure("settle_modes", [&] { compiled.settle_modes(ws, t + h); });
    // The real-time executor's per-block timed pass and the step-end crossings it shares with
    // the offline fixed-step run.
    measure("calc_outputs_at_hits", [&] {
      compiled.calc_outputs_at_hits(ws, t + h, all_hits.data(), [](int, const auto& evaluate) { evaluate(); });
    });
    measure("StepEndCrossings", [&] {
      crossings.fire(ws, t + h);
      crossings.remember(ws, t + h);
    });
    measure("accept_step", [&] { compiled.accept_step(ws, t + h); });
  }
  return counts;
}

// A block that allocates in calc_outputs: the harness must see it (its negative control).
class AllocatingBlock : public Block {
 public:
  AllocatingBlock() { declare_output("out", 1, Feedthrough::kNone); }
  std::string type_name() const override { return "allocating"; }
  void calc_outputs(const Context& context) const override {
    std::vector<double> scratch(8, context.time());
    escaped = scratch.data();
    context.output(0)[0] = scratch[3];
  }
};

TEST(Allocation, HarnessSeesABlockThatAllocates) {
  Diagram diagram;
  auto block = std::make_unique<AllocatingBlock>();
  block->set_name("leaky");
  diagram.add_block(std::move(block));
  diagram.validate();
  const CompiledDiagram compiled(std::move(diagram));
  const auto counts = count_allocations(compiled);
  EXPECT_EQ(counts.at("calc_outputs"), 200);
  EXPECT_GT(counts.at("calc_derivatives"), 0);  // it computes the outputs first
  EXPECT_EQ(counts.at("calc_zero_crossings"), 0);
}

TEST(Allocation, EveryRegisteredBlockTypeEvaluatesWithoutAllocating) {
  const BlockRegistry& registry = standard_registry();
  ASSERT_GE(registry.types().size(), 5u);
  std::set<std::string> covered;
  for (const Fixture& f : all_fixtures(registry)) {
    SCOPED_TRACE("fixture " + f.label + ": dut " + block_text(f));
    std::unique_ptr<CompiledDiagram> compiled;
    try {
      compiled = compile_text(diagram_text(f, registry), "allocation_" + f.label + ".yaml");
    } catch (const std::exception& e) {
      ADD_FAILURE() << "cannot build block type '" << f.type << "' (" << e.what()
                    << "); give it parameters in fixtures() in tests/framework/allocation_test.cc";
      continue;
    }
    for (const auto& [function, count] : count_allocations(*compiled))
      EXPECT_EQ(count, 0) << f.type << ": " << function << " allocated " << count << " times in 200 steps";
    covered.insert(f.type);
  }
  for (const std::string& type : registry.types()) EXPECT_TRUE(covered.count(type)) << type << " not exercised";
}

// The whole standard chain in one diagram, as the spec names it: constant, step, gains (scalar
// and matrix), sum and a limited integrator, driven through the fixed-step integrator.
TEST(Allocation, MixedDiagramEvaluatesWithoutAllocating) {
  auto compiled = compile_text(R"(rigflow: 1
name: allocation_mixed
blocks:
  offset: {type: constant, value: [0.1, -0.2]}
  kick:   {type: step, time: 0.5, before: 0, after: 1}
  spread: {type: gain, k: [[1], [-2]]}
  error:  {type: sum, signs: "+-"}
  mix:    {type: gain, k: [[-1, 0.5], [0.2, -3]]}
  scale:  {type: gain, k: 4}
  y:      {type: integrator, x0: [0, 0], lower: -0.3, upper: 0.3}
wires:
  - kick.out -> spread.in
  - spread.out -> error.in0
  - offset.out -> error.in1
  - error.out -> scale.in
  - scale.out -> y.in
  - y.out -> mix.in
)");
  ASSERT_GT(compiled->num_zero_crossings(), 0);
  for (const auto& [function, count] : count_allocations(*compiled))
    EXPECT_EQ(count, 0) << function << " allocated " << count << " times in 200 steps";
}

}  // namespace
}  // namespace rigflow::testing
