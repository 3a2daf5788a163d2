#include "framework/monitor/monitor_channel.h"

#include "framework/error.h"

namespace rigflow::monitor {
namespace {

// Appends the columns of `text` ("block.port[i:j]") to labels/offsets.
void add_signal(const CompiledDiagram& compiled, const std::string& text, std::vector<std::string>& labels,
                std::vector<int>& offsets) {
  const SourceLocation where{"--monitor-signals", 0, 0};
  const Endpoint e = parse_endpoint(text, where, /*allow_bare=*/false);
  const Diagram& diagram = compiled.diagram();
  const int b = diagram.block_index(e.block);
  if (b < 0) throw UserError("--monitor-signals: no block '" + e.block + "' in the diagram");
  const int port = diagram.block(b).output_index(e.port);
  if (port < 0) throw UserError("--monitor-signals: block '" + e.block + "' has no output '" + e.port + "'");
  const int width = diagram.block(b).outputs()[port].width;
  const int count = e.count < 0 ? width - e.first : e.count;
  if (e.first < 0 || count <= 0 || e.first + count > width)
    throw UserError("--monitor-signals: '" + text + "' is outside " + e.port_path() + " (width " +
                    std::to_string(width) + ")");
  for (int i = 0; i < count; ++i) {
    labels.push_back(width == 1 ? e.port_path() : e.port_path() + "[" + std::to_string(e.first + i) + "]");
    offsets.push_back(compiled.output_offset(b, port) + e.first + i);
  }
}

}  // namespace

MonitorChannel::MonitorChannel(const CompiledDiagram& compiled, ChannelOptions options) : options_(std::move(options)) {
  if (options_.sample_every < 1) options_.sample_every = 1;
  const Diagram& diagram = compiled.diagram();
  if (options_.signals.empty()) {
    for (const auto& logged : diagram.logged()) {
      const SignalSource& s = logged.source;
      const int width = s.width > 0 ? s.width : diagram.block(s.block).outputs()[s.port].width;
      for (int i = 0; i < width; ++i) {
        labels_.push_back(width == 1 ? logged.label : logged.label + "[" + std::to_string(i) + "]");
        offsets_.push_back(compiled.output_offset(s.block, s.port) + s.offset + i);
      }
    }
  } else {
    for (const auto& text : options_.signals) add_signal(compiled, text, labels_, offsets_);
  }
  for (int b = 0; b < diagram.num_blocks(); ++b) {
    const Block& block = diagram.block(b);
    for (size_t port = 0; port < block.outputs().size(); ++port) {
      const PortDeclaration& output = block.outputs()[port];
      if (output.value_labels.empty()) continue;
      supervisors_.push_back({block.name(), output.value_labels, static_cast<int>(labels_.size())});
      labels_.push_back(block.name() + "." + output.name);
      offsets_.push_back(compiled.output_offset(b, static_cast<int>(port)));
    }
  }
  for (const TunableMark& mark : diagram.tunables) {
    for (int i = 0; i < mark.size; ++i) {
      TunableSlot slot;
      slot.parameter = mark.label;
      slot.label = mark.size == 1 ? mark.label : mark.label + "[" + std::to_string(i) + "]";
      slot.element = i;
      slot.min = mark.min[i];
      slot.max = mark.max[i];
      slot.initial = mark.initial[i];
      slot.offset = compiled.parameter_offset(mark.block, mark.parameter) + i;
      slots_.push_back(std::move(slot));
    }
  }
  sample_.assign(2 + offsets_.size(), 0.0);
  samples_ = std::make_unique<realtime::RecordRing>(options_.sample_capacity, sample_.size());
  ticks_ = std::make_unique<realtime::RecordRing>(options_.tick_capacity, 3);
  changes_ = std::make_unique<realtime::RecordRing>(options_.change_capacity, 4);
  applied_ = std::make_unique<realtime::RecordRing>(options_.change_capacity, 4);
}

void MonitorChannel::add_external_column(const std::string& label, const double* source) {
  labels_.push_back(label);
  externals_.push_back(source);
  sample_.assign(2 + offsets_.size() + externals_.size(), 0.0);
  samples_ = std::make_unique<realtime::RecordRing>(options_.sample_capacity, sample_.size());
}

void MonitorChannel::after_tick(std::int64_t tick, double time, std::int64_t lateness_nanoseconds,
                                std::int64_t compute_nanoseconds, bool overrun) {
  const double tick_record[3] = {static_cast<double>(lateness_nanoseconds), static_cast<double>(compute_nanoseconds),
                                 overrun ? 1.0 : 0.0};
  if (!ticks_->try_push(tick_record)) ticks_dropped_.fetch_add(1, std::memory_order_relaxed);
  // The first tick at or after each multiple of sample_every (an overrun may skip the multiple).
  if (signals_ && tick >= next_sample_) {
    next_sample_ = (tick / options_.sample_every + 1) * options_.sample_every;
    double* record = sample_.data();
    record[0] = static_cast<double>(tick);
    record[1] = time;
    const std::size_t n = offsets_.size();
    for (std::size_t i = 0; i < n; ++i) record[2 + i] = signals_[offsets_[i]];
    for (std::size_t i = 0; i < externals_.size(); ++i) record[2 + n + i] = *externals_[i];
    if (!samples_->try_push(record)) samples_dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  // Between ticks: this tick's outputs are out, the next tick has not begun. A record is
  // [slot, value, serial, records after it in its group]; a group is applied only once all of
  // it is in the ring (the monitor thread pushes it record by record), so no tick ever
  // computes with part of a group.
  while (const double* change = changes_->front()) {
    const auto following = static_cast<std::size_t>(change[3]);
    if (changes_->size() < 1 + following) break;  // the rest of the group comes by the next tick
    const auto slot_index = static_cast<std::size_t>(change[0]);
    const double value = change[1], serial = change[2];
    changes_->pop();
    if (slot_index >= slots_.size()) continue;  // checked by request_changes; never trusted blindly
    if (parameters_) parameters_[slots_[slot_index].offset] = value;
    // Effective from the next tick.
    const double done[4] = {static_cast<double>(slot_index), value, static_cast<double>(tick + 1), serial};
    if (!applied_->try_push(done)) acknowledgements_dropped_.fetch_add(1, std::memory_order_relaxed);
  }
}

bool MonitorChannel::request_change(int slot, double value, std::int64_t serial) {
  return request_changes(&slot, &value, 1, serial);
}

bool MonitorChannel::request_changes(const int* slots, const double* values, int count, std::int64_t serial) {
  if (count < 1) return false;
  for (int i = 0; i < count; ++i)
    if (slots[i] < 0 || slots[i] >= static_cast<int>(slots_.size())) return false;
  // Only this thread pushes, and the loop only frees room, so the room seen here cannot shrink.
  if (changes_->capacity() - changes_->size() < static_cast<std::size_t>(count)) return false;
  for (int i = 0; i < count; ++i) {
    const double change[4] = {static_cast<double>(slots[i]), values[i], static_cast<double>(serial),
                              static_cast<double>(count - 1 - i)};
    changes_->try_push(change);
  }
  return true;
}

}  // namespace rigflow::monitor
