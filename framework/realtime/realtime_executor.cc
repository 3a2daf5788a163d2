#include "framework/realtime/realtime_executor.h"

#include "framework/simulator.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace rigflow::realtime {
namespace {

constexpr std::int64_t kNanosecondsPerSecond = 1000000000;

std::int64_t now_nanoseconds() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNanosecondsPerSecond + ts.tv_nsec;
}

void sleep_until(std::int64_t deadline) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(deadline / kNanosecondsPerSecond);
  ts.tv_nsec = static_cast<long>(deadline % kNanosecondsPerSecond);
  // Absolute time: a late wake-up does not shift later deadlines. Restart after a signal.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// CPU time of the calling thread: what a tick costs, without the time it was preempted.
std::int64_t thread_cpu_nanoseconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNanosecondsPerSecond + ts.tv_nsec;
}

void sleep_for(std::int64_t nanoseconds) { sleep_until(now_nanoseconds() + nanoseconds); }

// Columns every log record starts with.
constexpr int kFixedColumns = 5;  // tick, t, lateness, compute, overrun

}  // namespace

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::kNone: return "not stopped";
    case StopReason::kDuration: return "duration reached";
    case StopReason::kRequested: return "stop requested";
    case StopReason::kOverruns: return "too many consecutive overruns";
    case StopReason::kIoFailure: return "hardware input/output failed";
  }
  return "unknown";
}

RealtimeExecutor::RealtimeExecutor(const CompiledDiagram& compiled, RealtimeOptions options, RealtimeIo* io,
                                   LogConsumer* log)
    : compiled_(compiled), options_(std::move(options)), io_(io), log_(log), ws_(compiled.make_workspace()),
      integrator_(compiled, options_.method), crossings_(compiled) {
  const double period = options_.period;
  if (!(period > 0) || !std::isfinite(period)) throw std::invalid_argument("the period must be positive");
  if (options_.duration < 0) throw std::invalid_argument("the duration must not be negative");
  if (options_.max_consecutive_overruns < 1) throw std::invalid_argument("max_consecutive_overruns must be >= 1");
  const Diagram& diagram = compiled.diagram();
  // One timing slot per block, in evaluation order (a replaced block's stays empty).
  for (int b : compiled.evaluation_order()) statistics_.blocks.push_back({diagram.block(b).name()});
  statistics_.blocks.push_back({"(continuous states, fixed step)"});
  const double t0 = diagram.simulation.t_start;
  for (const SampleTime& rate : compiled.sample_times()) {
    const double ratio = rate.period / period;
    auto ticks = static_cast<std::int64_t>(std::llround(ratio));
    if (ticks < 1 || std::abs(ratio - static_cast<double>(ticks)) > 1e-9 * std::max(1.0, ratio)) {
      ticks = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(ratio - 1e-9)));
      std::ostringstream message;
      message << "warning: a discrete rate of " << rate.period << " s is not a multiple of the period " << period
              << " s; it runs every " << ticks << " ticks (" << static_cast<double>(ticks) * period << " s)";
      setup_warnings_.push_back(message.str());
    }
    rate_ticks_.push_back(ticks);
    rate_first_.push_back(std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil((rate.offset - t0) / period - 1e-9))));
  }
  rate_next_ = rate_first_;
  hits_.assign(rate_ticks_.size(), 0);
  for (const auto& logged : diagram.logged())
    for (int i = 0; i < logged.source.width; ++i)
      log_offsets_.push_back(compiled.output_offset(logged.source.block, logged.source.port) + logged.source.offset + i);
  const int io_columns = io_ ? static_cast<int>(io_->log_columns().size()) : 0;
  record_.assign(kFixedColumns + log_offsets_.size() + io_columns, 0.0);
  if (log_) ring_ = std::make_unique<RecordRing>(options_.log_capacity, record_.size());
  if (io_) io_->bind(ws_);
}

RealtimeExecutor::~RealtimeExecutor() {
  request_stop();
  if (loop_thread_.joinable()) loop_thread_.join();
  writer_done_.store(true);
  if (writer_thread_.joinable()) writer_thread_.join();
}

std::vector<std::string> RealtimeExecutor::log_columns() const {
  std::vector<std::string> columns = {"tick", "t", "lateness", "compute", "overrun"};
  for (const auto& label : column_labels(compiled_)) columns.push_back(label);
  if (io_)
    for (const auto& label : io_->log_columns()) columns.push_back(label);
  return columns;
}

void RealtimeExecutor::warn(const std::string& message) const {
  if (options_.warn) {
    options_.warn(message);
  } else {
    std::cerr << message << "\n";
  }
}

void RealtimeExecutor::reset_run() {
  compiled_.reset(ws_);
  rate_next_ = rate_first_;
  compiled_.settle_modes(ws_, compiled_.diagram().simulation.t_start);
}

void RealtimeExecutor::compute_outputs(double t, bool timed) {
  if (!timed) {
    compiled_.calc_outputs_at_hits(ws_, t, hits_.data());
    return;
  }
  compiled_.calc_outputs_at_hits(ws_, t, hits_.data(), [this](int position, const auto& evaluate) {
    const std::int64_t begin = now_nanoseconds();
    evaluate();
    const std::int64_t spent = now_nanoseconds() - begin;
    BlockTiming& timing = statistics_.blocks[position];
    timing.total_nanoseconds += spent;
    timing.max_nanoseconds = std::max(timing.max_nanoseconds, spent);
    ++timing.calls;
  });
}

// The offline fixed-step run's step (framework/simulator.cc, run_fixed_step), from the same parts.
void RealtimeExecutor::advance(double t, double t_next) {
  // After an overrun the gap spans skipped periods: it is integrated in steps of at most one
  // period, as if the ticks had run (the emulator's plant stays on its trajectory; one long
  // step would leave it, and the continuous states of a diagram with fast poles would blow up).
  const int steps = std::max(1, static_cast<int>(std::ceil((t_next - t) / options_.period - 1e-9)));
  const double h = (t_next - t) / steps;
  for (int i = 0; i < steps; ++i) integrator_.step(ws_, t + i * h, h);
  compiled_.calc_outputs(ws_, t_next);
  crossings_.fire(ws_, t_next);
}

// One tick at time t = t0 + tick * period; `t_previous` is the time of the previous computed
// tick (t itself for the first). Returns 0, or 1 if the IO failed.
std::int64_t RealtimeExecutor::tick_once(std::int64_t tick, double t, double t_previous, bool timed) {
  if (t > t_previous) {
    const std::int64_t begin = timed ? now_nanoseconds() : 0;
    advance(t_previous, t);
    if (timed) {
      BlockTiming& timing = statistics_.blocks.back();
      const std::int64_t spent = now_nanoseconds() - begin;
      timing.total_nanoseconds += spent;
      timing.max_nanoseconds = std::max(timing.max_nanoseconds, spent);
      ++timing.calls;
    }
  }
  last_io_nanoseconds_ = 0;
  if (io_) {
    const std::int64_t begin = now_nanoseconds();
    const bool read = io_->read_inputs(tick, t);
    last_io_nanoseconds_ = now_nanoseconds() - begin;
    if (!read) return 1;
  }
  bool any_hit = false;
  for (std::size_t r = 0; r < rate_next_.size(); ++r) {
    hits_[r] = tick >= rate_next_[r] ? 1 : 0;
    if (!hits_[r]) continue;
    any_hit = true;
    // The next hit on this rate's grid after `tick` (ticks skipped by an overrun are not replayed).
    const std::int64_t after = tick + 1 - rate_first_[r];
    rate_next_[r] = rate_first_[r] + (after + rate_ticks_[r] - 1) / rate_ticks_[r] * rate_ticks_[r];
  }
  compute_outputs(t, timed);
  if (any_hit) {
    compiled_.update_discrete_states(ws_, hits_.data());
    compiled_.settle_modes(ws_, t);
  }
  compiled_.accept_step(ws_, t);
  crossings_.remember(ws_, t);
  if (io_) {
    const std::int64_t begin = now_nanoseconds();
    const bool written = io_->write_outputs(tick, t);
    last_io_nanoseconds_ += now_nanoseconds() - begin;
    if (!written) return 1;
  }
  return 0;
}

void RealtimeExecutor::lock_memory() {
  if (memory_locked_ || !options_.realtime_priority) return;
  memory_locked_ = true;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    setup_warnings_.push_back(std::string("warning: mlockall failed (") + std::strerror(errno) +
                              "): page faults may delay the loop; raise the memlock limit or run with CAP_IPC_LOCK");
}

double RealtimeExecutor::preflight() {
  // Locked before the pre-flight (which then measures without page faults, as the loop runs)
  // and not between rt's arming and its first tick, where mlockall took tens of milliseconds.
  lock_memory();
  reset_run();
  RealtimeIo* io = io_;
  io_ = nullptr;  // no hardware during the pre-flight
  // The pre-flight runs on an ordinary thread that other processes (and, in a virtual machine,
  // the host) may interrupt. Each tick's cost is therefore the least CPU time it took over
  // three identical replays of the same ticks; the worst tick is the largest of those.
  std::vector<std::int64_t> cost(static_cast<std::size_t>(std::max(options_.preflight_ticks, 0)), INT64_MAX);
  for (int repetition = 0; repetition < 3; ++repetition) {
    reset_run();
    for (int k = 0; k < options_.preflight_ticks; ++k) {
      const std::int64_t begin = thread_cpu_nanoseconds();
      tick_once(k, tick_time(k), tick_time(k == 0 ? 0 : k - 1), options_.time_blocks);
      cost[k] = std::min(cost[k], thread_cpu_nanoseconds() - begin);
    }
  }
  std::int64_t worst = 0;
  for (std::int64_t c : cost) worst = std::max(worst, c);
  io_ = io;
  for (auto& timing : statistics_.blocks) timing.total_nanoseconds = timing.max_nanoseconds = timing.calls = 0;
  reset_run();
  const double worst_seconds = static_cast<double>(worst) * 1e-9;
  statistics_.preflight_worst_compute_seconds = worst_seconds;
  preflight_done_ = false;
  if (worst_seconds > options_.preflight_budget * options_.period) {
    std::ostringstream message;
    message << "pre-flight: the worst compute time over " << options_.preflight_ticks << " ticks is "
            << worst_seconds * 1e6 << " us, more than " << options_.preflight_budget * 100 << " % of the period "
            << options_.period * 1e6 << " us; choose a period of at least "
            << worst_seconds / options_.preflight_budget * 1e6 << " us";
    throw PreflightRefusal(message.str());
  }
  preflight_done_ = true;
  return worst_seconds;
}

void RealtimeExecutor::begin_offline() {
  preflight_done_ = false;  // offline ticks move the run away from the pre-flight's reset
  reset_run();
  offline_previous_tick_ = -1;
}

bool RealtimeExecutor::offline_tick(std::int64_t tick) {
  if (offline_previous_tick_ < 0 ? tick != 0 : tick <= offline_previous_tick_)
    throw std::invalid_argument("offline ticks must start at 0 and increase");
  // Exactly the loop's arithmetic: both times from tick numbers.
  const double t_previous = tick_time(std::max<std::int64_t>(offline_previous_tick_, 0));
  offline_previous_tick_ = tick;
  return tick_once(tick, tick_time(tick), t_previous, /*timed=*/false) == 0;
}

void RealtimeExecutor::start(LoopHooks hooks) {
  if (loop_thread_.joinable()) throw std::logic_error("the executor was already started");
  // A caller that ran the pre-flight itself (rigflow rt, before waiting for the rig's first
  // frame) is not made to wait for a second one while the rig's frames queue on its socket.
  if (!preflight_done_) preflight();
  lock_memory();
  std::atomic<bool> go{false};
  running_.store(true, std::memory_order_release);
  loop_thread_ = std::thread([this, hooks, &go] {
    while (!go.load(std::memory_order_acquire)) sleep_for(100000);
    loop(hooks);
  });
  if (options_.realtime_priority) {
    sched_param parameter{};
    parameter.sched_priority = options_.priority;
    const int error = pthread_setschedparam(loop_thread_.native_handle(), SCHED_FIFO, &parameter);
    if (error != 0)
      setup_warnings_.push_back(std::string("warning: cannot run the loop with SCHED_FIFO priority ") +
                                std::to_string(options_.priority) + " (" + std::strerror(error) +
                                "): timing is best effort; grant CAP_SYS_NICE or an rtprio limit");
  }
  if (options_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(options_.cpu, &set);
    const int error = pthread_setaffinity_np(loop_thread_.native_handle(), sizeof(set), &set);
    if (error != 0)
      setup_warnings_.push_back("warning: cannot pin the loop to CPU " + std::to_string(options_.cpu) + " (" +
                                std::strerror(error) + ")");
  }
  for (const auto& message : setup_warnings_) warn(message);
  writer_done_.store(false);
  if (log_) log_->begin(log_columns());
  writer_thread_ = std::thread([this] { writer(); });
  go.store(true, std::memory_order_release);
  // `go` lives on this stack frame: wait until the loop thread has seen it.
  while (running_.load(std::memory_order_acquire) && !started_.load(std::memory_order_acquire)) sleep_for(100000);
}

void RealtimeExecutor::loop(LoopHooks hooks) {
  started_.store(true, std::memory_order_release);
  if (hooks.loop_begin) hooks.loop_begin();
  const std::int64_t period = std::llround(options_.period * 1e9);
  const std::int64_t last_tick =
      options_.duration > 0 ? std::llround(options_.duration / options_.period) : INT64_MAX;
  // The first deadline one period from now, so the thread has settled before it.
  const std::int64_t start = now_nanoseconds() + period;
  std::int64_t tick = 0, previous_tick = 0, consecutive = 0;
  StopReason reason = StopReason::kNone;
  while (true) {
    const std::int64_t deadline = start + tick * period;
    sleep_until(deadline);
    const std::int64_t wake = now_nanoseconds();
    if (stop_requested_.load(std::memory_order_relaxed)) {
      reason = StopReason::kRequested;
      break;
    }
    const double t = tick_time(tick);
    const bool failed = tick_once(tick, t, tick_time(previous_tick), options_.time_blocks) != 0;
    const std::int64_t end = now_nanoseconds();
    statistics_.lateness.add(wake - deadline);
    statistics_.compute.add(end - wake);
    statistics_.diagram.add(end - wake - last_io_nanoseconds_);
    ++statistics_.ticks;
    std::int64_t next = tick + 1;
    const bool overrun = end > start + next * period;
    if (overrun) {
      // Skip to the first deadline still ahead: whole periods, no burst of late ticks.
      next = (end - start) / period + 1;
      statistics_.skipped_periods += std::min(next, last_tick + 1) - tick - 1;  // none beyond the end
      ++statistics_.overruns;
      ++consecutive;
      statistics_.max_consecutive_overruns = std::max(statistics_.max_consecutive_overruns, consecutive);
      overrun_counter_.fetch_add(1, std::memory_order_relaxed);
    } else {
      consecutive = 0;
    }
    if (ring_) {
      double* record = record_.data();
      record[0] = static_cast<double>(tick);
      record[1] = t;
      record[2] = static_cast<double>(wake - deadline) * 1e-9;
      record[3] = static_cast<double>(end - wake) * 1e-9;
      record[4] = overrun ? 1.0 : 0.0;
      const double* signals = ws_.signals.data();
      const std::size_t logged = log_offsets_.size();
      for (std::size_t i = 0; i < logged; ++i) record[kFixedColumns + i] = signals[log_offsets_[i]];
      if (io_) io_->fill_log_columns(record + kFixedColumns + logged);
      if (!ring_->try_push(record)) dropped_counter_.fetch_add(1, std::memory_order_relaxed);
    }
    if (options_.observer) options_.observer->after_tick(tick, t, wake - deadline, end - wake, overrun);
    if (failed) {
      if (io_) io_->write_safe_outputs();
      reason = StopReason::kIoFailure;
      break;
    }
    if (consecutive >= options_.max_consecutive_overruns) {
      if (io_) io_->write_safe_outputs();
      reason = StopReason::kOverruns;
      break;
    }
    if (next > last_tick) {
      reason = StopReason::kDuration;
      break;
    }
    previous_tick = tick;
    tick = next;
  }
  if (reason != StopReason::kIoFailure && reason != StopReason::kOverruns && io_) io_->write_safe_outputs();
  stop_reason_ = reason;
  if (hooks.loop_end) hooks.loop_end();
  running_.store(false, std::memory_order_release);
}

void RealtimeExecutor::writer() {
  std::int64_t reported_overruns = 0, reported_drops = 0;
  std::int64_t next_warning = now_nanoseconds();
  const auto interval = static_cast<std::int64_t>(options_.warning_interval * 1e9);
  while (true) {
    const bool loop_done = !running_.load(std::memory_order_acquire);
    bool any = false;
    if (ring_) {
      while (const double* record = ring_->front()) {
        log_->record(record);
        ring_->pop();
        ++statistics_.log_records_written;
        any = true;
      }
    }
    const std::int64_t now = now_nanoseconds();
    if (now >= next_warning || loop_done) {
      // Rate-limited: at most one warning of each kind per interval, with the count since the last.
      const std::int64_t overruns = overrun_counter_.load(std::memory_order_relaxed);
      const std::int64_t drops = dropped_counter_.load(std::memory_order_relaxed);
      if (overruns > reported_overruns)
        warn("warning: " + std::to_string(overruns - reported_overruns) + " overrun(s) (total " +
             std::to_string(overruns) + "); whole periods were skipped");
      if (drops > reported_drops)
        warn("warning: log ring buffer full: " + std::to_string(drops - reported_drops) +
             " record(s) dropped (total " + std::to_string(drops) + ")");
      reported_overruns = overruns;
      reported_drops = drops;
      next_warning = now + interval;
    }
    if (loop_done && (!ring_ || ring_->front() == nullptr)) break;
    if (!any) sleep_for(1000000);
  }
  if (log_) log_->end();
}

StopReason RealtimeExecutor::wait() {
  if (loop_thread_.joinable()) loop_thread_.join();
  if (writer_thread_.joinable()) writer_thread_.join();
  statistics_.log_records_dropped = dropped_counter_.load();
  return stop_reason_;
}

}  // namespace rigflow::realtime
