// Proves that evaluating a compiled diagram allocates nothing once it is initialised.
//
// This test binary replaces the global allocation functions: every operator new / new[] (plain,
// nothrow, aligned) and also malloc, calloc, realloc and the aligned C allocators, because Eigen
// allocates its temporaries with malloc, not with operator new. While `counting` is set every
// call is counted. Each registered block type is put in a small diagram of its own (its inputs
// fed by sine waves), so a failure names the block and the evaluation function that allocated.
// Every block type in the standard registry must be covered: a new type that cannot be built
// from its documented defaults needs an entry in fixtures() in tests/support/block_fixtures.cc.
#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <map>
#include <new>
#include <set>
#include <sstream>

#include "framework/fixed_step.h"
#include "framework/values.h"
#include "tests/support/block_fixtures.h"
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
                    << "); give it parameters in fixtures() in tests/support/block_fixtures.cc";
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
