#include "hwio/interlocks.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "framework/error.h"
#include "hwio/rig_link.h"

namespace rigflow::hwio {
namespace {

const char* relation_of(GuardCondition::Kind kind) {
  switch (kind) {
    case GuardCondition::kLess: return "<";
    case GuardCondition::kLessEqual: return "<=";
    case GuardCondition::kGreater: return ">";
    case GuardCondition::kGreaterEqual: return ">=";
    default: return "?";
  }
}

// Whole ticks in `seconds`, rounding up (a dwell of 0.5 s at 1 ms: 500 ticks).
std::int64_t ticks_in(double seconds, double period) {
  return static_cast<std::int64_t>(std::ceil(seconds / period - 1e-9));
}

}  // namespace

Interlocks::Interlocks(const RigSpec& rig, double period) : rig_(rig), period_(period) {
  for (const auto& sensor : rig.sensors) {
    slots_.push_back(sensor.name.empty() ? -1 : program_.add_variable(sensor.name));
    sensor_labels_.push_back("channel " + std::to_string(sensor.channel) + " (" + channel_name(sensor) +
                             (sensor.name.empty() ? "" : ", " + sensor.name) + ")");
  }
  for (const auto& actuator : rig.actuators)
    actuator_labels_.push_back(channel_name(actuator) + " (channel " + std::to_string(actuator.channel) + ")");
  saturation_.assign(rig.actuators.size(), {});
  if (std::isfinite(rig.max_saturated))
    max_run_ticks_ = static_cast<std::int64_t>(std::floor(rig.max_saturated / period + 1e-9));
  if (rig.arm_when.condition.empty()) return;
  try {
    condition_ = program_.add_condition(rig.arm_when.condition, 0.0, "'arm_when'");
    evaluator_ = std::make_unique<GuardEvaluator>(program_);
  } catch (const std::invalid_argument& e) {
    throw UserError(rig.arm_when.where, std::string("'arm_when': ") + e.what());
  }
  const auto& conditions = program_.conditions();
  for (int c = 0; c < static_cast<int>(conditions.size()); ++c) {
    const GuardCondition& node = conditions[c];
    if (node.kind == GuardCondition::kAnd || node.kind == GuardCondition::kOr) continue;
    const std::string left = program_.expression_text(node.left);
    const std::string right = program_.expression_text(node.right);
    const char* relation = relation_of(node.kind);
    terms_.push_back({c, node.left, node.right, relation, left + " " + relation + " " + right, left});
  }
  dwell_ticks_ = ticks_in(rig.arm_when.dwell, period);
}

Interlocks::~Interlocks() = default;

void Interlocks::set_arm_timeout(double seconds) {
  arm_timeout_ = seconds;
  timeout_tick_ = seconds < 0 ? -1 : ticks_in(seconds, period_);
}

void Interlocks::load_values(const double* sensor_values) {
  if (!evaluator_) return;
  double* values = evaluator_->values();
  for (std::size_t s = 0; s < slots_.size(); ++s)
    if (slots_[s] >= 0) values[slots_[s]] = sensor_values[s];
}

const Interlocks::Term& Interlocks::weakest_term() const {
  const Term* weakest = &terms_.front();
  double least = evaluator_->condition_value(weakest->condition);
  for (const Term& term : terms_) {
    const double z = evaluator_->condition_value(term.condition);
    if (z < least) least = z, weakest = &term;
  }
  return *weakest;
}

int Interlocks::describe_term(char* out, std::size_t size) const {
  const Term& term = weakest_term();
  return std::snprintf(out, size, "its term '%s' fails: %s = %.9g, not %s %.9g", term.text.c_str(),
                       term.left_text.c_str(), evaluator_->expression(term.left), term.relation,
                       evaluator_->expression(term.right));
}

bool Interlocks::check_sensors(std::int64_t tick, const double* sensor_values) {
  load_values(sensor_values);
  const double seconds = static_cast<double>(tick) * period_;
  if (!armed()) {
    // The dwell is of consecutive ticks seen: periods an overrun skipped were not observed.
    if (tick != last_tick_ + 1) held_since_ = -1;
    last_tick_ = tick;
    const bool holds = condition_ < 0 || evaluator_->condition_holds(condition_);
    if (!holds) {
      held_since_ = -1;
    } else {
      if (held_since_ < 0) held_since_ = tick;
      if (tick - held_since_ >= dwell_ticks_) {
        armed_at_tick_ = tick;
        armed_.store(true, std::memory_order_release);  // armed_at_tick_ before it
      }
    }
    if (armed()) return true;  // arm_when holds, and the limits lie around it
    if (timeout_tick_ >= 0 && tick >= timeout_tick_) {
      const int used = std::snprintf(message_, sizeof message_,
                                     "not armed within the arm time-out of %.6g s: at tick %" PRId64
                                     " (%.6g s) arm_when '%s' %s; ",
                                     arm_timeout_, tick, seconds, rig_.arm_when.condition.c_str(),
                                     held_since_ >= 0 ? "held, but not yet for its dwell" : "does not hold");
      if (held_since_ < 0 && used > 0 && static_cast<std::size_t>(used) < sizeof message_)
        describe_term(message_ + used, sizeof message_ - used);
      return false;
    }
    return true;
  }
  for (std::size_t s = 0; s < rig_.sensors.size(); ++s) {
    const RigChannelSpec& sensor = rig_.sensors[s];
    const double value = sensor_values[s];
    if (value >= sensor.lowest && value <= sensor.highest) continue;
    const bool above = value > sensor.highest;
    std::snprintf(message_, sizeof message_,
                  "sensor limit: %s reads %.9g at tick %" PRId64 " (%.6g s), %s its limit %.6g (limits [%.6g, %.6g])",
                  sensor_labels_[s].c_str(), value, tick, seconds, above ? "above" : "below",
                  above ? sensor.highest : sensor.lowest, sensor.lowest, sensor.highest);
    return false;
  }
  if (rig_.arm_when.disarm_when_lost && condition_ >= 0 && !evaluator_->condition_holds(condition_)) {
    const int used = std::snprintf(message_, sizeof message_,
                                   "arm_when '%s' no longer holds at tick %" PRId64 " (%.6g s), disarmed "
                                   "(disarm_when_lost): ",
                                   rig_.arm_when.condition.c_str(), tick, seconds);
    if (used > 0 && static_cast<std::size_t>(used) < sizeof message_)
      describe_term(message_ + used, sizeof message_ - used);
    return false;
  }
  return true;
}

bool Interlocks::account_commands(std::int64_t tick, const double* asked, const double* sent) {
  ++armed_ticks_;
  for (std::size_t a = 0; a < saturation_.size(); ++a) {
    ActuatorSaturation& s = saturation_[a];
    if (sent[a] == asked[a]) {  // (a NaN asked for is clipped: it became the safe value)
      s.run_start = -1;
      continue;
    }
    ++s.clipped_ticks;
    if (s.run_start < 0) s.run_start = tick;
    const std::int64_t run = tick - s.run_start + 1;
    s.longest_run = std::max(s.longest_run, run);
    if (run > max_run_ticks_) {
      std::snprintf(message_, sizeof message_,
                    "saturated: the envelope clipped %s for %" PRId64 " ticks in a row (%.6g s) up to tick %" PRId64
                    ", longer than max_saturated %.6g s",
                    actuator_labels_[a].c_str(), run, static_cast<double>(run) * period_, tick, rig_.max_saturated);
      return false;
    }
  }
  return true;
}

std::string Interlocks::saturation_report() const {
  std::ostringstream out;
  for (std::size_t a = 0; a < saturation_.size(); ++a) {
    const ActuatorSaturation& s = saturation_[a];
    const double share =
        armed_ticks_ > 0 ? 100.0 * static_cast<double>(s.clipped_ticks) / static_cast<double>(armed_ticks_) : 0;
    out << std::setprecision(3) << "saturation: " << channel_name(rig_.actuators[a]) << " clipped in "
        << s.clipped_ticks << " of " << armed_ticks_ << " armed ticks (" << share << " %), longest run " << s.longest_run << " ticks ("
        << static_cast<double>(s.longest_run) * period_ * 1e3 << " ms)\n";
  }
  return out.str();
}

std::string Interlocks::unmet_condition() const {
  if (!evaluator_) return "";
  char text[512];
  describe_term(text, sizeof text);
  return "arm_when '" + rig_.arm_when.condition + "' does not hold: " + text;
}

}  // namespace rigflow::hwio
