// The real-time side of the live monitor (docs/monitor.md). The loop thread calls after_tick()
// (it is the executor's TickObserver); everything crosses between threads through lock-free
// single-producer/single-consumer rings allocated here, before the run:
//   loop -> monitor: one sample of the monitored signals every `sample_every` ticks, and every
//                    tick's lateness, compute time and overrun flag (for live statistics);
//   monitor -> loop: parameter changes, already checked, applied by the loop between ticks (a
//                    group of changes sent together is applied in one and the same gap);
//   loop -> monitor: which change was applied at which tick.
// after_tick() allocates nothing, takes no lock and looks nothing up by name.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/realtime/realtime_executor.h"
#include "framework/realtime/ring_buffer.h"

namespace rigflow::monitor {

// One element of a tunable parameter, e.g. "controller.K[2]".
struct TunableSlot {
  std::string label;
  std::string parameter;  // "controller.K"
  int element = 0;
  double min = 0, max = 0, initial = 0;
  int offset = 0;  // into Workspace::parameters
};

// An output whose values are named (a supervisor's mode, Block::label_output_values); one of
// the monitored columns.
struct SupervisorView {
  std::string block;
  std::vector<std::string> modes;
  int column = 0;  // index into the sample values
};

struct ChannelOptions {
  // Signals to stream: "block.port", "block.port[i]" or "block.port[i:j]". Empty: the diagram's
  // logged signals. Supervisor modes are always added.
  std::vector<std::string> signals;
  int sample_every = 10;            // ticks between samples
  std::size_t sample_capacity = 8192;  // samples the ring holds (the monitor drains it every 20 ms)
  std::size_t tick_capacity = 65536;   // per-tick statistics records
  std::size_t change_capacity = 256;   // pending parameter changes
};

class MonitorChannel : public realtime::TickObserver {
 public:
  // Throws UserError for an unknown signal. `compiled` must outlive the channel.
  MonitorChannel(const CompiledDiagram& compiled, ChannelOptions options);

  // Where the loop's signals and parameters live (the executor's workspace); before the run starts.
  void attach(Workspace& workspace) {
    signals_ = workspace.signals.data();
    parameters_ = workspace.parameters.data();
  }

  void after_tick(std::int64_t tick, double time, std::int64_t lateness_nanoseconds,
                  std::int64_t compute_nanoseconds, bool overrun) override;

  // A column read from outside the workspace (rt --twin's residuals): `source` is read on the
  // loop thread at each sample and must live as long as the channel. Before the run.
  void add_external_column(const std::string& label, const double* source);

  // --- monitor side (one consumer thread) ---
  const std::vector<std::string>& columns() const { return labels_; }
  const std::vector<TunableSlot>& tunables() const { return slots_; }
  const std::vector<SupervisorView>& supervisors() const { return supervisors_; }
  int sample_every() const { return options_.sample_every; }
  // Queues a change of tunable slot `slot` (range already checked). False if the queue is full.
  bool request_change(int slot, double value, std::int64_t serial);
  // Queues `count` changes that the loop applies together, between the same two ticks (a new
  // operating point: x0 and u0 at once). All or nothing: false (nothing queued) if the queue
  // has no room for all of them or a slot is unknown.
  bool request_changes(const int* slots, const double* values, int count, std::int64_t serial);
  // Sample records: [tick, t, value...] (width 2 + columns().size()).
  realtime::RecordRing& samples() { return *samples_; }
  // Tick records: [lateness ns, compute ns, overrun 0/1].
  realtime::RecordRing& ticks() { return *ticks_; }
  // Applied changes: [slot, value, tick, serial].
  realtime::RecordRing& applied() { return *applied_; }
  std::int64_t samples_dropped() const { return samples_dropped_.load(std::memory_order_relaxed); }
  std::int64_t ticks_dropped() const { return ticks_dropped_.load(std::memory_order_relaxed); }
  std::int64_t acknowledgements_dropped() const { return acknowledgements_dropped_.load(std::memory_order_relaxed); }

 private:
  ChannelOptions options_;
  std::vector<std::string> labels_;
  std::vector<int> offsets_;  // into the workspace's signals, per column
  std::vector<const double*> externals_;  // the columns after those, read from elsewhere
  std::vector<TunableSlot> slots_;
  std::vector<SupervisorView> supervisors_;
  const double* signals_ = nullptr;
  double* parameters_ = nullptr;
  std::int64_t next_sample_ = 0;  // loop thread only
  std::vector<double> sample_;  // scratch record, sized once
  std::unique_ptr<realtime::RecordRing> samples_, ticks_, changes_, applied_;
  std::atomic<std::int64_t> samples_dropped_{0}, ticks_dropped_{0}, acknowledgements_dropped_{0};
};

}  // namespace rigflow::monitor
