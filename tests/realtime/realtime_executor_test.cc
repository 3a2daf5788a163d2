// The real-time executor: same results as the offline fixed-step run, no allocation and no
// mutex on the loop thread, a stalled log writer never stalls the loop, overruns skip whole
// periods and stop the run after N in a row, the pre-flight refuses a period it cannot meet.
#include "framework/realtime/realtime_executor.h"

#include <dlfcn.h>
#include <pthread.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <new>
#include <thread>

#include "framework/diagram.h"
#include "framework/loader.h"
#include "hwio/in_memory_rig.h"
#include "hwio/register.h"
#include "hwio/rig_file.h"
#include "hwio/rig_binding.h"
#include "hwio/rig_link.h"
#include "hwio/rig_twin.h"
#include "tests/realtime/test_blocks.h"
#include "tests/support/test_support.h"

// The replacements below pair operator new with malloc and operator delete with free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

// ---- counting hooks, active only on a thread that sets `watched` ----
namespace {
thread_local bool watched = false;
std::atomic<long> allocations_on_watched{0};
std::atomic<long> mutex_locks_on_watched{0};
}  // namespace

void* operator new(std::size_t size) {
  if (watched) allocations_on_watched.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

// Interposes pthread_mutex_lock (which std::mutex uses) to count locks taken on the loop thread.
extern "C" int pthread_mutex_lock(pthread_mutex_t* mutex) {
  using Function = int (*)(pthread_mutex_t*);
  static Function real = reinterpret_cast<Function>(dlsym(RTLD_NEXT, "pthread_mutex_lock"));
  if (watched) mutex_locks_on_watched.fetch_add(1);
  return real(mutex);
}

namespace rigflow::testing {
namespace {

using realtime::LogConsumer;
using realtime::RealtimeExecutor;
using realtime::RealtimeIo;
using realtime::RealtimeOptions;
using realtime::StopReason;

// A first-order lag closed through a sample-and-hold at 4 periods: two rates, a continuous state.
std::string lag_diagram(double period) {
  return "rigflow: 1\nname: sampled_lag\nblocks:\n"
         "  u: {type: step, time: 0.01, before: 0, after: 1}\n"
         "  error: {type: sum, signs: \"+-\"}\n"
         "  hold: {type: sample_hold, period: " + std::to_string(4 * period) + "}\n"
         "  rate: {type: gain, k: 20}\n"
         "  y: {type: integrator, x0: 0}\n"
         "wires: [u.out -> error.in0, y.out -> error.in1, error.out -> hold.in, hold.out -> rate.in, rate.out -> y.in]\n"
         "log: [y.out, hold.out]\n";
}

class CollectingLog : public LogConsumer {
 public:
  void begin(const std::vector<std::string>& columns) override { columns_ = columns; }
  void record(const double* values) override { rows.emplace_back(values, values + columns_.size()); }
  int column(const std::string& name) const {
    for (size_t i = 0; i < columns_.size(); ++i)
      if (columns_[i] == name) return static_cast<int>(i);
    return -1;
  }
  std::vector<std::vector<double>> rows;

 private:
  std::vector<std::string> columns_;
};

// IO that counts calls, can fail at a tick and can stall (spin) on chosen ticks.
class FakeIo : public RealtimeIo {
 public:
  bool read_inputs(std::int64_t tick, double) override {
    ++reads;
    if (stall_every > 0 && tick % stall_every == stall_phase) spin(stall_seconds);
    return fail_at < 0 || tick < fail_at;  // ticks may be skipped: fail at the first one >= fail_at
  }
  bool write_outputs(std::int64_t, double) override {
    ++writes;
    return true;
  }
  void write_safe_outputs() override { ++safe_writes; }
  const char* failure_message() const override { return "fake sensor time-out"; }
  static void spin(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
    }
  }
  std::int64_t fail_at = -1;
  std::int64_t stall_every = 0, stall_phase = 0;
  double stall_seconds = 0;
  long reads = 0, writes = 0, safe_writes = 0;
};

RealtimeOptions quiet_options(double period, double duration) {
  RealtimeOptions options;
  options.period = period;
  options.duration = duration;
  options.warn = [](const std::string&) {};
  return options;
}

TEST(RealtimeExecutor, MatchesOfflineFixedStepRun) {
  const double period = 0.005;
  auto compiled = compile(lag_diagram(period));
  // An overrun (a stall of the shared machine) skips periods, after which the run legitimately
  // differs from the offline one: compare the ticks before the first overrun, and retry a run
  // (up to five times) until most of it is comparable.
  CollectingLog log;
  FakeIo io;
  int comparable = 0;
  std::string report;
  for (int attempt = 0; attempt < 5 && comparable < 60; ++attempt) {
    log.rows.clear();
    io = FakeIo();
    RealtimeExecutor executor(*compiled, quiet_options(period, 0.4), &io, &log);
    executor.start();
    ASSERT_EQ(executor.wait(), StopReason::kDuration);
    comparable = 0;
    while (comparable < static_cast<int>(log.rows.size()) && log.rows[comparable][0] == comparable) ++comparable;
    report = executor.statistics().report(period);
    if (executor.statistics().overruns == 0) {
      ASSERT_EQ(static_cast<int>(log.rows.size()), 81);  // ticks 0..80
    }
  }
  ASSERT_GE(comparable, 60) << report;
  SimulationSpec spec;
  spec.t_end = 0.4;
  spec.dt_out = period;
  spec.solver.method = SolverMethod::kRk4;
  spec.solver.step = period;
  Simulator simulator(*compiled, spec);
  ResultTable offline;
  simulator.run(offline);
  ASSERT_EQ(offline.rows(), 81);
  const int y = log.column("y.out[0]"), hold = log.column("hold.out[0]");
  ASSERT_GE(y, 0);
  for (int k = 0; k < comparable; ++k) {
    EXPECT_EQ(log.rows[k][0], k);
    // One fixed-step core serves both (framework/fixed_step.h): the same bits, not close ones.
    EXPECT_EQ(log.rows[k][1], offline.times()[k]);
    EXPECT_EQ(log.rows[k][y], offline.value(k, offline.column("y.out[0]"))) << "tick " << k;
    EXPECT_EQ(log.rows[k][hold], offline.value(k, offline.column("hold.out[0]"))) << "tick " << k;
  }
  // And the closed loop settles at the step height, as the analysis of the loop says.
  EXPECT_NEAR(log.rows.back()[y], 1.0, 1e-3);
  EXPECT_EQ(io.reads, static_cast<long>(log.rows.size()));
  EXPECT_EQ(io.writes, static_cast<long>(log.rows.size()));
  EXPECT_EQ(io.safe_writes, 1);  // disarmed at the end
}

TEST(RealtimeExecutor, LoopAllocatesNothingAndLocksNoMutex) {
  // The counters themselves must be able to see what they count.
  std::thread([] {
    watched = true;
    void* probe = ::operator new(32);  // a direct call: never elided, unlike a new-expression
    ::operator delete(probe);
    std::mutex mutex;
    mutex.lock();
    mutex.unlock();
    watched = false;
  }).join();
  ASSERT_EQ(allocations_on_watched.exchange(0), 1);
  ASSERT_GE(mutex_locks_on_watched.exchange(0), 1);

  auto compiled = compile(lag_diagram(0.001));
  CollectingLog log;
  FakeIo io;
  RealtimeExecutor executor(*compiled, quiet_options(0.001, 0.2), &io, &log);
  executor.start({[] { watched = true; }, [] { watched = false; }});
  executor.wait();
  // Every period is either computed or skipped (a busy machine may skip some).
  EXPECT_EQ(executor.statistics().ticks + executor.statistics().skipped_periods, 201);
  EXPECT_GT(executor.statistics().ticks, 20);
  EXPECT_EQ(allocations_on_watched.load(), 0);
  EXPECT_EQ(mutex_locks_on_watched.load(), 0);
}

// The same while zero crossings fire and modes switch on the loop thread (the step-end crossings
// and CompiledDiagram::settle_modes): a held sine, clipped, drives a limited integrator that
// reaches both of its limits and leaves them within the run.
TEST(RealtimeExecutor, ModedLoopAllocatesNothingAndLocksNoMutex) {
  auto compiled = compile(
      "rigflow: 1\nname: moded\nblocks:\n"
      "  drive: {type: sine, amplitude: 3, frequency: 5}\n"
      "  hold: {type: sample_hold, period: 0.004}\n"
      "  clip: {type: saturation, lower: -1, upper: 1}\n"
      "  y: {type: integrator, x0: 0, lower: -0.02, upper: 0.02}\n"
      "wires: [drive.out -> hold.in, hold.out -> clip.in, clip.out -> y.in]\n"
      "log: [clip.out, y.out]\n");
  ASSERT_GT(compiled->num_zero_crossings(), 0);
  CollectingLog log;
  FakeIo io;
  RealtimeExecutor executor(*compiled, quiet_options(0.001, 0.25), &io, &log);
  executor.start({[] { watched = true; }, [] { watched = false; }});
  executor.wait();
  EXPECT_GT(executor.statistics().ticks, 20);
  EXPECT_EQ(allocations_on_watched.load(), 0);
  EXPECT_EQ(mutex_locks_on_watched.load(), 0);
  const int clip = log.column("clip.out[0]"), y = log.column("y.out[0]");
  ASSERT_GE(y, 0);
  int clipped = 0, high = 0, low = 0;
  for (const auto& row : log.rows) {
    clipped += std::abs(row[clip]) == 1.0;
    high += row[y] == 0.02;
    low += row[y] == -0.02;
  }
  EXPECT_GT(clipped, 0);
  EXPECT_GT(high, 0);
  EXPECT_GT(low, 0);
}

// The same on the rig path as `rigflow rt` runs it: the pendulum's controller with the plant
// replaced by the rig (replaced blocks left out of the compiled schedule), the real HostLink decoding sensor frames,
// checking the safety envelope and encoding commands, over an in-memory rig. The rig file's
// interlocks run too: the in-memory rig's wobble passes through arm_when's window for about 60
// ticks in every 200, so the loop evaluates arm_when unarmed, arms after its dwell, and then
// checks the sensor limits and counts saturation on every tick.
TEST(RealtimeExecutor, RigLoopWithReplacedBlocksAllocatesNothingAndLocksNoMutex) {
  hwio::RigSpec rig = hwio::load_rig_file(source_path("diagrams/rigs/tlip_udp.yaml"));
  rig.sensor_timeout = 1.0;  // a loaded test machine may be slow to start the loop
  rig.arm_when.dwell = 0.005;  // 5 ticks seen in a row: an overrun restarts the dwell
  Diagram diagram =
      build_diagram(load_diagram_file(source_path("diagrams/tlip_momentum.yaml")), hwio::standard_and_hwio_registry());
  CompileOptions compile;
  for (const std::string& name : rig.replaces) compile.replaced_blocks.push_back(diagram.block_index(name));
  ASSERT_FALSE(compile.replaced_blocks.empty());
  const CompiledDiagram compiled(std::move(diagram), compile);
  RealtimeOptions options = quiet_options(0.001, 0.3);
  hwio::InMemoryRig transport(rig);
  hwio::HostLink link(rig, compiled, transport);
  CollectingLog log;
  RealtimeExecutor executor(compiled, options, &link, &log);
  ASSERT_TRUE(link.wait_for_rig(1.0));
  executor.start({[] { watched = true; }, [] { watched = false; }});
  EXPECT_EQ(executor.wait(), StopReason::kDuration) << link.failure_message();
  EXPECT_GT(executor.statistics().ticks, 20);
  EXPECT_GE(transport.frames_answered(), executor.statistics().ticks);  // every tick sent its commands
  EXPECT_EQ(link.frames_lost(), 0);
  ASSERT_FALSE(rig.arm_when.condition.empty());
  EXPECT_GT(link.interlocks().armed_at_tick(), 0);  // unarmed ticks first, then armed ones
  EXPECT_GT(link.interlocks().armed_ticks(), 20);
  EXPECT_EQ(allocations_on_watched.load(), 0);
  EXPECT_EQ(mutex_locks_on_watched.load(), 0);
}

// The interlocks' stops, formatting their messages on the loop thread, allocate nothing either:
// a sensor limit the in-memory rig's wobble crosses once armed (theta1 reaches 0.2346 rad), an
// arm time-out with an arm_when the wobble never meets, and arm_when lost (disarm_when_lost).
StopReason run_interlocked_rig_loop(hwio::RigSpec rig, double arm_timeout, std::string* message) {
  rig.sensor_timeout = 1.0;
  rig.arm_when.dwell = 0.005;
  Diagram diagram =
      build_diagram(load_diagram_file(source_path("diagrams/tlip_momentum.yaml")), hwio::standard_and_hwio_registry());
  CompileOptions compile;
  for (const std::string& name : rig.replaces) compile.replaced_blocks.push_back(diagram.block_index(name));
  const CompiledDiagram compiled(std::move(diagram), compile);
  hwio::InMemoryRig transport(rig);
  hwio::HostLink link(rig, compiled, transport);
  link.interlocks().set_arm_timeout(arm_timeout);
  CollectingLog log;
  RealtimeExecutor executor(compiled, quiet_options(0.001, 1.0), &link, &log);
  EXPECT_TRUE(link.wait_for_rig(1.0));
  executor.start({[] { watched = true; }, [] { watched = false; }});
  const StopReason reason = executor.wait();
  *message = link.failure_message();
  return reason;
}

TEST(RealtimeExecutor, InterlockStopsOnTheRigLoopAllocateNothing) {
  hwio::RigSpec rig = hwio::load_rig_file(source_path("diagrams/rigs/tlip_udp.yaml"));
  rig.sensors[0].highest = 0.2;
  std::string message;
  EXPECT_EQ(run_interlocked_rig_loop(rig, -1, &message), StopReason::kIoFailure);
  EXPECT_EQ(message.rfind("sensor limit: channel 0 (plant.x[0], theta1) reads 0.2", 0), 0u) << message;
  rig = hwio::load_rig_file(source_path("diagrams/rigs/tlip_udp.yaml"));
  rig.arm_when.condition = "abs(theta1 - 0.1356) > 1";  // a left side longer than a short string holds
  EXPECT_EQ(run_interlocked_rig_loop(rig, 0.05, &message), StopReason::kIoFailure);
  EXPECT_EQ(message.rfind("not armed within the arm time-out of 0.05 s: at tick ", 0), 0u) << message;
  EXPECT_NE(message.find("its term 'abs(theta1 - 0.1356) > 1' fails: abs(theta1 - 0.1356) = "), std::string::npos)
      << message;
  rig = hwio::load_rig_file(source_path("diagrams/rigs/tlip_udp.yaml"));
  rig.arm_when.disarm_when_lost = true;  // the wobble leaves the window it armed in
  EXPECT_EQ(run_interlocked_rig_loop(rig, -1, &message), StopReason::kIoFailure);
  EXPECT_NE(message.find("no longer holds at tick "), std::string::npos) << message;
  EXPECT_EQ(allocations_on_watched.load(), 0);
  EXPECT_EQ(mutex_locks_on_watched.load(), 0);
}

// `rt --twin` on the same loop: the twin (hwio/rig_twin.h) steps its own executor on the loop
// thread every tick, resynchronises every 10 ms and checks a warning alarm and a stopping one.
// The in-memory rig's wobble is no pendulum, so the residuals are large: the warning is raised
// and the stopping alarm then ends the run, all without allocating or locking.
TEST(RealtimeExecutor, RigLoopWithATwinAllocatesNothingAndLocksNoMutex) {
  const std::string path = "diagrams/rigs/tlip_udp.yaml";
  hwio::RigSpec rig = hwio::load_rig_text(file_text(source_path(path)) +
                                              "twin:\n  resync: 10 ms\n  alarms:\n"
                                              "    - {channel: theta2_rate, above: 1e-4, for: 5 ms}\n"
                                              "    - {channel: theta2_rate, above: 1e-4, for: 100 ms, stop: true}\n",
                                          path);
  rig.sensor_timeout = 1.0;
  rig.arm_when.dwell = 0.005;
  const std::string controller = "diagrams/tlip_momentum.yaml";
  auto build = [&] { return build_diagram(load_diagram_file(source_path(controller)), hwio::standard_and_hwio_registry()); };
  Diagram diagram = build();
  CompileOptions compile;
  compile.replaced_blocks = hwio::replaced_block_indices(rig, diagram, controller);
  const CompiledDiagram compiled(std::move(diagram), compile);
  Diagram model = build();
  CompileOptions model_compile;
  model_compile.replaced_blocks = hwio::twin_replaced_blocks(rig, model, controller);
  hwio::RigTwin twin(rig, std::make_unique<CompiledDiagram>(std::move(model), model_compile), 0.001);
  hwio::InMemoryRig transport(rig);
  hwio::HostLink link(rig, compiled, transport);
  link.attach_twin(&twin);
  CollectingLog log;
  RealtimeExecutor executor(compiled, quiet_options(0.001, 2.0), &link, &log);
  ASSERT_TRUE(link.wait_for_rig(1.0));
  executor.start({[] { watched = true; }, [] { watched = false; }});
  EXPECT_EQ(executor.wait(), StopReason::kIoFailure);
  EXPECT_STREQ(link.failure_message(),
               "twin alarm: the residual of theta2_rate (plant.x[3]) stayed above 0.0001 for 100 ms");
  EXPECT_NE(twin.take_warning(), nullptr);
  EXPECT_EQ(allocations_on_watched.load(), 0);
  EXPECT_EQ(mutex_locks_on_watched.load(), 0);
}

// A log consumer that blocks until released: the writer thread is stuck inside it.
class StalledLog : public LogConsumer {
 public:
  void begin(const std::vector<std::string>&) override {}
  void record(const double*) override {
    while (!released.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ++records;
  }
  std::atomic<bool> released{false};
  long records = 0;
};

TEST(RealtimeExecutor, StalledWriterNeverStallsTheLoopAndDropsAreCounted) {
  auto compiled = compile(lag_diagram(0.001));
  StalledLog log;
  RealtimeOptions options = quiet_options(0.001, 0.1);
  options.log_capacity = 16;
  RealtimeExecutor executor(*compiled, options, nullptr, &log);
  executor.start();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (executor.running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_FALSE(executor.running()) << "the loop waited for the stalled writer";
  log.released = true;
  executor.wait();
  const auto& statistics = executor.statistics();
  EXPECT_EQ(statistics.ticks, 101 - statistics.skipped_periods);
  EXPECT_EQ(statistics.log_records_written, 16);  // what the ring held
  EXPECT_EQ(statistics.log_records_dropped, statistics.ticks - 16);
  EXPECT_EQ(log.records, 16);
}

TEST(RealtimeExecutor, OverrunsSkipWholePeriods) {
  const double period = 0.002;
  auto compiled = compile(lag_diagram(period));
  CollectingLog log;
  FakeIo io;
  io.stall_every = 25;  // every 25th tick takes 2.5 periods
  io.stall_phase = 10;
  io.stall_seconds = 2.5 * period;
  RealtimeExecutor executor(*compiled, quiet_options(period, 0.2), &io, &log);
  executor.start();
  EXPECT_EQ(executor.wait(), StopReason::kDuration);
  const auto& statistics = executor.statistics();
  EXPECT_GE(statistics.overruns, 4);
  EXPECT_GE(statistics.skipped_periods, 2 * 4);
  // The log shows the gaps: the tick after an overrun is the first deadline still ahead.
  long gaps = 0;
  for (size_t i = 1; i < log.rows.size(); ++i) {
    const double step = log.rows[i][0] - log.rows[i - 1][0];
    const auto previous = static_cast<std::int64_t>(log.rows[i - 1][0]);
    if (previous % 25 == 10) {
      EXPECT_GE(step, 3) << "after the stall at tick " << previous;  // 2.5 periods: two skipped
      EXPECT_NE(log.rows[i - 1][4], 0.0);
    } else if (log.rows[i - 1][4] != 0.0) {
      EXPECT_GE(step, 2) << "after the overrun at tick " << previous;  // a preemption on a busy machine
    } else {
      EXPECT_EQ(step, 1);
    }
    gaps += static_cast<long>(step) - 1;
  }
  EXPECT_EQ(gaps, statistics.skipped_periods);
  EXPECT_EQ(static_cast<long>(log.rows.size()), statistics.ticks);
}

// After an overrun the states cross the skipped periods in steps of one period, as if the ticks
// had run: for y' = -a y, RK4 with step h multiplies y by R(-a h) = 1 - ah + (ah)^2/2 - (ah)^3/6
// + (ah)^4/24 per period, so at tick k, y = R(-a h)^k exactly, gaps or not. One RK4 step across
// a gap of 6 periods (a h = 3 there) would multiply by R(-3) = 1.375 instead: y would grow.
TEST(RealtimeExecutor, SkippedPeriodsAreIntegratedPeriodByPeriod) {
  const double period = 0.005, a = 100.0;
  auto compiled = compile("rigflow: 1\nname: decay\nblocks:\n  y: {type: integrator, x0: 1}\n"
                          "  k: {type: gain, k: -100}\nwires: [y.out -> k.in, k.out -> y.in]\nlog: [y.out]\n");
  CollectingLog log;
  FakeIo io;
  io.stall_every = 20;  // every 20th tick takes 5.5 periods: 5 skipped
  io.stall_phase = 3;
  io.stall_seconds = 5.5 * period;
  RealtimeExecutor executor(*compiled, quiet_options(period, 0.3), &io, &log);
  executor.start();
  EXPECT_EQ(executor.wait(), StopReason::kDuration);
  ASSERT_GE(executor.statistics().skipped_periods, 5);
  const double ah = a * period;
  const double R = 1 - ah + ah * ah / 2 - ah * ah * ah / 6 + ah * ah * ah * ah / 24;
  const int y = log.column("y.out[0]");
  ASSERT_GE(y, 0);
  for (const auto& row : log.rows) {
    const double expected = std::pow(R, row[0]);
    EXPECT_NEAR(row[y], expected, 1e-12 + 1e-9 * expected) << "tick " << row[0];
  }
}

TEST(RealtimeExecutor, ConsecutiveOverrunsPutSafeStateAndStop) {
  const double period = 0.001;
  auto compiled = compile(lag_diagram(period));
  FakeIo io;
  io.stall_every = 1;
  io.stall_phase = 0;
  io.stall_seconds = 1.5 * period;
  RealtimeOptions options = quiet_options(period, 1.0);
  options.max_consecutive_overruns = 3;
  RealtimeExecutor executor(*compiled, options, &io, nullptr);
  executor.start();
  EXPECT_EQ(executor.wait(), StopReason::kOverruns);
  EXPECT_EQ(executor.statistics().ticks, 3);
  EXPECT_EQ(io.safe_writes, 1);
}

TEST(RealtimeExecutor, IoFailureStopsWithSafeOutputsAndCompleteLog) {
  auto compiled = compile(lag_diagram(0.001));
  CollectingLog log;
  FakeIo io;
  io.fail_at = 20;
  RealtimeExecutor executor(*compiled, quiet_options(0.001, 1.0), &io, &log);
  executor.start();
  EXPECT_EQ(executor.wait(), StopReason::kIoFailure);
  EXPECT_EQ(io.safe_writes, 1);
  ASSERT_FALSE(log.rows.empty());
  EXPECT_GE(log.rows.back()[0], 20);  // the failing tick is in the log
  EXPECT_LT(log.rows.end()[-2][0], 20);
  EXPECT_EQ(static_cast<long>(log.rows.size()), executor.statistics().ticks);
}

TEST(RealtimeExecutor, PreflightRefusesAPeriodItCannotMeet) {
  auto compiled = compile(
      "rigflow: 1\nname: slow\nblocks:\n  u: {type: constant, value: 1}\n  slow: {type: busy, seconds: 200e-6}\n"
      "wires: [u.out -> slow.in]\n");
  RealtimeExecutor executor(*compiled, quiet_options(100e-6, 1.0));
  try {
    executor.start();
    FAIL() << "a 200 us block was accepted at a 100 us period";
  } catch (const realtime::PreflightRefusal& e) {  // a SimulationError: rigflow exits 1 with a plain error
    EXPECT_NE(std::string(e.what()).find("pre-flight"), std::string::npos) << e.what();
  }
  RealtimeExecutor relaxed(*compiled, quiet_options(1e-3, 0.01));
  const double worst = relaxed.preflight();
  EXPECT_GE(worst, 200e-6);
  EXPECT_LT(worst, 0.8e-3);
}

TEST(RealtimeExecutor, TimesEveryBlock) {
  auto compiled = compile(
      "rigflow: 1\nname: slow\nblocks:\n  u: {type: constant, value: 1}\n  slow: {type: busy, seconds: 50e-6}\n"
      "wires: [u.out -> slow.in]\n");
  RealtimeExecutor executor(*compiled, quiet_options(1e-3, 0.05));
  executor.start();
  executor.wait();
  const auto& blocks = executor.statistics().blocks;
  const auto slow = std::find_if(blocks.begin(), blocks.end(), [](const auto& b) { return b.name == "slow"; });
  ASSERT_NE(slow, blocks.end());
  EXPECT_GE(static_cast<double>(slow->total_nanoseconds) / static_cast<double>(slow->calls), 50e3);
  EXPECT_NE(executor.statistics().report(1e-3).find("slow"), std::string::npos);
}

// The diagram's share of a tick leaves out the IO: a link that spends 300 us reading its
// sensors on every tick shows in the compute time, not in the diagram time. Without block
// timing the report says the per-block table was not measured.
TEST(RealtimeExecutor, DiagramTimeLeavesOutTheIo) {
  const double period = 2e-3;
  auto compiled = compile(lag_diagram(period));
  FakeIo io;
  io.stall_every = 1;
  io.stall_seconds = 300e-6;
  RealtimeOptions options = quiet_options(period, 0.1);
  options.time_blocks = false;
  RealtimeExecutor executor(*compiled, options, &io);
  executor.start();
  EXPECT_EQ(executor.wait(), StopReason::kDuration);
  const auto& statistics = executor.statistics();
  ASSERT_GT(statistics.diagram.count(), 0);
  EXPECT_EQ(statistics.diagram.count(), statistics.compute.count());
  EXPECT_GE(statistics.compute.percentile(0.01), 300'000);
  // The lag diagram takes microseconds; 150 us leaves room for a preempted tick or two.
  EXPECT_LT(statistics.diagram.percentile(0.5), 150'000);
  EXPECT_NE(statistics.report(period).find("not measured (--no-block-timing)"), std::string::npos);
  for (const auto& block : statistics.blocks) EXPECT_EQ(block.calls, 0) << block.name;
}

}  // namespace
}  // namespace rigflow::testing
