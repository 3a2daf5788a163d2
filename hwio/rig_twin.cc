#include "hwio/rig_twin.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "framework/error.h"
#include "hwio/rig_link.h"

namespace rigflow::hwio {
namespace {

std::int64_t thread_cpu_nanoseconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

}  // namespace

// The model's hardware: the host's commands go in where the controller's outputs would be, and
// the modelled sensor values come out of the replaced blocks' ports.
class RigTwin::ModelIo : public realtime::RealtimeIo {
 public:
  ModelIo(const RigSpec& rig, const CompiledDiagram& model) {
    for (const auto& channel : rig.actuators) command_offsets.push_back(input_source_offset(model, channel));
    for (const auto& channel : rig.sensors) sensor_offsets.push_back(output_signal_offset(model, channel));
    commands.assign(command_offsets.size(), 0.0);
    modelled.assign(sensor_offsets.size(), 0.0);
  }
  void bind(Workspace& workspace) override { signals = workspace.signals.data(); }
  bool read_inputs(std::int64_t, double) override {
    for (std::size_t a = 0; a < command_offsets.size(); ++a) signals[command_offsets[a]] = commands[a];
    return true;
  }
  bool write_outputs(std::int64_t, double) override {
    for (std::size_t s = 0; s < sensor_offsets.size(); ++s) modelled[s] = signals[sensor_offsets[s]];
    return true;
  }
  void write_safe_outputs() override {}

  std::vector<int> command_offsets, sensor_offsets;
  std::vector<double> commands, modelled;
  double* signals = nullptr;
};

RigTwin::RigTwin(const RigSpec& rig, std::unique_ptr<CompiledDiagram> model, double period)
    : rig_(rig), model_(std::move(model)), period_(period) {
  io_ = std::make_unique<ModelIo>(rig, *model_);
  realtime::RealtimeOptions options;
  options.period = period;
  options.realtime_priority = false;  // it runs on the loop's thread, never on one of its own
  options.time_blocks = false;
  options.preflight_ticks = 0;
  options.log_capacity = 1;
  executor_ = std::make_unique<realtime::RealtimeExecutor>(*model_, options, io_.get(), nullptr);
  const std::size_t sensors = rig.sensors.size();
  residual_.assign(sensors, 0.0);
  squares_.assign(sensors, 0.0);
  worst_.assign(sensors, 0.0);
  worst_tick_.assign(sensors, -1);
  counted_.assign(sensors, 0);
  for (const RigTwinAlarm& alarm : rig.twin.alarms) {
    const RigChannelSpec& channel = rig.sensors[alarm.sensor];
    std::ostringstream message;
    message << "twin alarm: the residual of " << channel.name << " (" << channel_name(channel) << ") stayed above "
            << alarm.above << " for " << alarm.duration * 1e3 << " ms";
    alarm_messages_.push_back(message.str());
  }
  const std::size_t actuators = rig.actuators.size(), slots = static_cast<std::size_t>(rig.twin.command_delay) + 1;
  sent_.resize(slots * actuators);
  for (std::size_t slot = 0; slot < slots; ++slot)
    for (std::size_t a = 0; a < actuators; ++a) sent_[slot * actuators + a] = rig.actuators[a].safe;
  alarm_since_.assign(rig.twin.alarms.size(), -1);
  alarm_raised_.assign(rig.twin.alarms.size(), 0);
  if (rig.twin.resync <= 0) return;
  // Resynchronising needs every state element of every simulated block on a sensor channel.
  const Diagram& diagram = model_->diagram();
  std::string unmeasured;
  for (const std::string& name : rig.replaces) {
    const int b = diagram.block_index(name);
    const Block& block = diagram.block(b);
    if (block.num_states() == 0) continue;
    const int port = block.state_output_port();
    if (port < 0) {
      unmeasured += (unmeasured.empty() ? "" : "; ") + ("block '" + name + "' has no output that is its state");
      continue;
    }
    const std::string& port_name = block.outputs()[port].name;
    for (int i = 0; i < block.num_states(); ++i) {
      int sensor = -1;
      for (std::size_t s = 0; s < sensors; ++s)
        if (rig.sensors[s].block == name && rig.sensors[s].port == port_name && rig.sensors[s].element == i)
          sensor = static_cast<int>(s);
      if (sensor < 0) {
        unmeasured += (unmeasured.empty() ? "" : "; ") + ("no sensor channel carries " + name + "." + port_name + "[" +
                                                          std::to_string(i) + "]");
        continue;
      }
      state_offsets_.push_back(model_->state_offset(b) + i);
      state_sensors_.push_back(sensor);
    }
  }
  if (!unmeasured.empty())
    throw UserError(rig.twin.resync_where,
                    "'resync' puts the twin on the measured state, but the state is not fully measured: " + unmeasured +
                        " (use 'resync: never')");
  resync_ticks_ = std::max<std::int64_t>(1, std::llround(rig.twin.resync / period));
}

RigTwin::~RigTwin() = default;

double RigTwin::preflight(int ticks) {
  std::vector<std::int64_t> cost(static_cast<std::size_t>(std::max(ticks, 0)), INT64_MAX);
  for (std::size_t a = 0; a < rig_.actuators.size(); ++a) io_->commands[a] = rig_.actuators[a].safe;
  for (int repetition = 0; repetition < 3; ++repetition) {
    executor_->begin_offline();
    for (int k = 0; k < ticks; ++k) {
      const std::int64_t begin = thread_cpu_nanoseconds();
      executor_->offline_tick(k);
      cost[k] = std::min(cost[k], thread_cpu_nanoseconds() - begin);
    }
  }
  started_ = false;
  std::int64_t worst = 0;
  for (std::int64_t c : cost) worst = std::max(worst, c);
  return static_cast<double>(worst) * 1e-9;
}

bool RigTwin::step(std::int64_t tick, const double* measured, const double* applied, bool armed) {
  if (!started_) {
    executor_->begin_offline();
    started_ = true;
    // The first tick computes from the rig's state where the twin may be put on it.
    if (resync_ticks_ > 0) resynchronise(measured);
    next_resync_ = resync_ticks_;
  }
  // offline_tick advances to this tick under the last tick's commands (in the signals since its
  // read), then its read writes these: the ones sent command_delay ticks ago.
  const std::size_t actuators = io_->commands.size(), slots = sent_.size() / std::max<std::size_t>(actuators, 1);
  std::copy(applied, applied + actuators, sent_.begin() + static_cast<std::ptrdiff_t>(sent_next_ * actuators));
  sent_next_ = (sent_next_ + 1) % std::max<std::size_t>(slots, 1);
  const double* acting = sent_.data() + sent_next_ * actuators;  // the oldest: command_delay ticks ago
  std::copy(acting, acting + actuators, io_->commands.begin());
  executor_->offline_tick(tick);
  // The outputs offline_tick computed are this tick's, before the new commands act.
  for (std::size_t s = 0; s < residual_.size(); ++s) {
    residual_[s] = measured[s] - io_->modelled[s];
    squares_[s] += residual_[s] * residual_[s];
    ++counted_[s];
    if (std::abs(residual_[s]) > worst_[s]) worst_[s] = std::abs(residual_[s]), worst_tick_[s] = tick;
  }
  check_alarms(tick, armed);
  // After this tick's residual: the measured state is this tick's, the next tick advances from it.
  if (resync_ticks_ > 0 && tick >= next_resync_) {
    resynchronise(measured);
    next_resync_ = tick + resync_ticks_;
  }
  return *stop_message_ == '\0';
}

void RigTwin::resynchronise(const double* measured) {
  Eigen::VectorXd& states = executor_->observed_workspace().states;
  for (std::size_t i = 0; i < state_offsets_.size(); ++i) states[state_offsets_[i]] = measured[state_sensors_[i]];
}

void RigTwin::check_alarms(std::int64_t tick, bool armed) {
  for (std::size_t a = 0; a < rig_.twin.alarms.size(); ++a) {
    const RigTwinAlarm& alarm = rig_.twin.alarms[a];
    if (!armed || std::abs(residual_[alarm.sensor]) <= alarm.above) {  // (a NaN residual counts as above)
      alarm_since_[a] = -1;
      alarm_raised_[a] = 0;  // the next excursion warns again
      continue;
    }
    if (alarm_since_[a] < 0) alarm_since_[a] = tick;
    if (alarm_raised_[a] || static_cast<double>(tick - alarm_since_[a]) * period_ < alarm.duration) continue;
    alarm_raised_[a] = 1;
    if (alarm.stop) stop_message_ = alarm_messages_[a].c_str();
    else pending_warning_.store(static_cast<int>(a), std::memory_order_release);
  }
}

const char* RigTwin::take_warning() {
  const int a = pending_warning_.exchange(-1, std::memory_order_acq_rel);
  return a < 0 ? nullptr : alarm_messages_[a].c_str();
}

std::vector<std::string> RigTwin::log_columns() const {
  std::vector<std::string> columns;
  for (const auto& channel : rig_.sensors) columns.push_back("twin.modelled." + channel_name(channel));
  for (const auto& channel : rig_.sensors) columns.push_back("twin.residual." + channel_name(channel));
  return columns;
}

void RigTwin::fill_log_columns(double* values) const {
  std::size_t at = 0;
  for (double value : io_->modelled) values[at++] = value;
  for (double value : residual_) values[at++] = value;
}

std::string RigTwin::report() const {
  std::ostringstream out;
  for (std::size_t s = 0; s < residual_.size(); ++s) {
    out << "twin: " << channel_name(rig_.sensors[s]) << ": residual RMS "
        << (counted_[s] > 0 ? std::sqrt(squares_[s] / static_cast<double>(counted_[s])) : 0.0) << ", worst "
        << worst_[s] << " at tick " << worst_tick_[s] << " (" << counted_[s] << " ticks)\n";
  }
  return out.str();
}

}  // namespace rigflow::hwio
