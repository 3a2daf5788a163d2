// Runs a compiled diagram in real time: a thread of its own wakes at absolute deadlines
// (clock_nanosleep on CLOCK_MONOTONIC) and each tick does read inputs -> compute -> write
// outputs, then advances the continuous states by one fixed step. It runs the compiled
// schedule with the offline fixed-step run's parts (framework/fixed_step.h: the integrator and
// the step-end zero crossings; CompiledDiagram::settle_modes), so a tick computes what an
// offline step to the same time does. The blocks the hardware replaces were named when the
// diagram was compiled (CompileOptions): the IO writes their outputs and nothing evaluates them.
// Discrete blocks are computed at their own sample hits. Overruns are counted and whole
// periods skipped (never a catch-up burst); after N consecutive overruns the outputs go to
// their safe state and the run stops. Every tick is logged through a lock-free ring buffer to
// a writer thread; a full ring is counted and reported.
//
// The loop itself allocates nothing, takes no lock and looks nothing up by name: everything
// (the compiled schedule, hit tables, histograms, the log ring) is prepared before it starts.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/error.h"
#include "framework/fixed_step.h"
#include "framework/realtime/ring_buffer.h"
#include "framework/realtime/statistics.h"

namespace rigflow::realtime {

// The hardware side of the loop. Called on the loop thread: implementations must not
// allocate, lock or block (a transport polls a non-blocking socket, for instance).
class RealtimeIo {
 public:
  virtual ~RealtimeIo() = default;
  // Called once by the executor's constructor, before any tick: where the signals live.
  virtual void bind(Workspace& /*workspace*/) {}
  // Before the outputs are computed. False: inputs lost (link down, sensor time-out); the
  // executor then writes the safe outputs and stops with failure_message().
  virtual bool read_inputs(std::int64_t tick, double time) = 0;
  // After the outputs are computed. False: as for read_inputs.
  virtual bool write_outputs(std::int64_t tick, double time) = 0;
  // Puts every actuator at its safe value. Called on stop, failure and too many overruns.
  virtual void write_safe_outputs() = 0;
  // Why the last read or write failed (a string that lives as long as the object).
  virtual const char* failure_message() const { return "hardware input/output failed"; }
  // Extra columns this IO adds to every log record (raw channel values, link counters).
  virtual std::vector<std::string> log_columns() const { return {}; }
  virtual void fill_log_columns(double* /*values*/) const {}
};

// Receives log records on the writer thread (never on the loop thread).
class LogConsumer {
 public:
  virtual ~LogConsumer() = default;
  virtual void begin(const std::vector<std::string>& columns) = 0;
  virtual void record(const double* values) = 0;
  virtual void end() {}
};

// Sees every tick on the loop thread, after its outputs were written and its record logged (a
// live monitor, framework/monitor/). Must not allocate, lock or block. A parameter it changes
// there (in Workspace::parameters) takes effect from the next tick.
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void after_tick(std::int64_t tick, double time, std::int64_t lateness_nanoseconds,
                          std::int64_t compute_nanoseconds, bool overrun) = 0;
};

// Test hooks, called on the loop thread right before the first tick and after the last.
struct LoopHooks {
  std::function<void()> loop_begin;
  std::function<void()> loop_end;
};

struct RealtimeOptions {
  double period = 1e-3;       // seconds
  double duration = 0.0;      // seconds of run time; 0: until stop()
  FixedStepMethod method = FixedStepMethod::kRk4;
  bool realtime_priority = true;  // try SCHED_FIFO and mlockall
  int priority = 80;              // SCHED_FIFO priority
  int cpu = -1;                   // pin the loop thread to this CPU; -1: any
  int max_consecutive_overruns = 10;  // then safe state and stop
  int preflight_ticks = 200;          // ticks run before arming to measure compute time
  double preflight_budget = 0.8;      // refuse if worst compute > budget * period
  std::size_t log_capacity = 65536;   // records in the ring buffer
  bool time_blocks = true;            // time every block's output calculation
  double warning_interval = 1.0;      // seconds between overrun warnings (rate limit)
  std::function<void(const std::string&)> warn;  // receives warnings; default: stderr
  TickObserver* observer = nullptr;  // not owned; may be null
};

// The pre-flight found the period too short for the diagram's measured compute time. A choice
// of the user's (the rig file's period, or --period), so rigflow reports it as a plain error
// with exit status 1, not as an internal one.
class PreflightRefusal : public SimulationError {
 public:
  using SimulationError::SimulationError;
};

enum class StopReason { kNone, kDuration, kRequested, kOverruns, kIoFailure };
const char* to_string(StopReason reason);

class RealtimeExecutor {
 public:
  // `io` may be null (pure simulation in real time). `log` may be null (no log).
  RealtimeExecutor(const CompiledDiagram& compiled, RealtimeOptions options, RealtimeIo* io = nullptr,
                   LogConsumer* log = nullptr);
  ~RealtimeExecutor();
  RealtimeExecutor(const RealtimeExecutor&) = delete;
  RealtimeExecutor& operator=(const RealtimeExecutor&) = delete;

  // Runs the diagram's ticks without waiting and without the IO; returns the worst compute
  // time in seconds. Throws PreflightRefusal if it exceeds preflight_budget * period.
  double preflight();
  // Pre-flight (unless preflight() already ran and nothing ticked since), then starts the loop
  // thread (and the writer thread). Throws on refusal.
  void start(LoopHooks hooks = {});
  // Asks the loop to stop at the next tick (safe to call from a signal-watching thread).
  void request_stop() { stop_requested_.store(true, std::memory_order_relaxed); }
  // Waits for the loop to end, flushes the log; returns why it stopped.
  StopReason wait();
  bool running() const { return running_.load(std::memory_order_acquire); }

  // Replay (rigflow replay): the loop's ticks run now, one call each, with the IO and without
  // waiting or timing. begin_offline() resets the run; offline_tick(tick) then runs `tick`
  // (strictly increasing; gaps are skipped periods) with the same time and step the loop
  // would use, so the same inputs give bit-identical outputs. False: the IO's read failed.
  void begin_offline();
  bool offline_tick(std::int64_t tick);

  const RunStatistics& statistics() const { return statistics_; }  // complete after wait()
  const std::vector<std::string>& warnings() const { return setup_warnings_; }
  std::vector<std::string> log_columns() const;
  const Workspace& workspace() const { return ws_; }
  // For a TickObserver that changes tunable parameters between ticks (framework/monitor/).
  Workspace& observed_workspace() { return ws_; }
  std::int64_t overruns_so_far() const { return overrun_counter_.load(std::memory_order_relaxed); }

 private:
  void reset_run();
  // t_start + tick * period: the offline fixed-step run's grid formula, so the times agree.
  double tick_time(std::int64_t tick) const {
    return compiled_.diagram().simulation.t_start + static_cast<double>(tick) * options_.period;
  }
  void compute_outputs(double t, bool timed);    // discrete blocks only at their hits
  void advance(double t, double t_next);         // states t -> t_next, then zero crossings
  void lock_memory();  // mlockall once, if realtime_priority
  // Returns 0, or 1 if the IO failed; the time spent in the IO goes to last_io_nanoseconds_.
  std::int64_t tick_once(std::int64_t tick, double t, double t_previous, bool timed);
  void loop(LoopHooks hooks);
  void writer();
  void warn(const std::string& message) const;

  const CompiledDiagram& compiled_;
  RealtimeOptions options_;
  RealtimeIo* io_;
  LogConsumer* log_;
  Workspace ws_;
  FixedStepIntegrator integrator_;
  StepEndCrossings crossings_;

  // Prepared before the loop: indices, never names.
  std::vector<std::int64_t> rate_ticks_;  // per rate: period in ticks (>= 1)
  std::vector<std::int64_t> rate_first_;  // per rate: first tick with a hit
  std::vector<std::int64_t> rate_next_;   // per rate: next tick with a hit
  std::vector<unsigned char> hits_;
  std::vector<int> log_offsets_;
  std::vector<double> record_;
  std::unique_ptr<RecordRing> ring_;

  RunStatistics statistics_;
  std::int64_t last_io_nanoseconds_ = 0;  // the last tick's time in read_inputs and write_outputs
  std::vector<std::string> setup_warnings_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> running_{false};
  std::atomic<bool> started_{false};
  std::atomic<bool> writer_done_{false};
  std::atomic<std::int64_t> overrun_counter_{0};
  std::atomic<std::int64_t> dropped_counter_{0};
  std::int64_t offline_previous_tick_ = 0;
  bool preflight_done_ = false;  // preflight() passed and the run was reset after it
  bool memory_locked_ = false;
  StopReason stop_reason_ = StopReason::kNone;
  std::thread loop_thread_, writer_thread_;
};

}  // namespace rigflow::realtime
