#include "hwio/faults.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "framework/error.h"
#include "framework/values.h"

namespace rigflow::hwio {
namespace {

// "A:B" -> the two numbers; `usage` is the item's form for the error message.
std::pair<double, double> number_pair(const std::string& value, const std::string& usage,
                                      double (*number)(const std::string&)) {
  const auto colon = value.find(':');
  if (colon == std::string::npos) throw UserError("--fault: expected " + usage);
  return {number(value.substr(0, colon)), number(value.substr(colon + 1))};
}

double fault_number(const std::string& text) {
  static const Scope scope;
  return evaluate_scalar(text, scope, SourceLocation{"--fault", 0, 0});
}

}  // namespace

FaultSpec parse_faults(const std::string& text) {
  FaultSpec faults;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.empty()) continue;
    const auto equals = item.find('=');
    if (equals == std::string::npos) throw UserError("--fault: '" + item + "' is not key=value");
    const std::string key = item.substr(0, equals), value = item.substr(equals + 1);
    if (key == "drop") faults.drop = fault_number(value);
    else if (key == "corrupt") faults.corrupt = fault_number(value);
    else if (key == "duplicate") faults.duplicate = fault_number(value);
    else if (key == "delay") faults.delay = fault_number(value);
    else if (key == "cut" && value.find(':') == std::string::npos) faults.cut_after = fault_number(value);
    else if (key == "cut") {
      std::tie(faults.cut_after, faults.cut_length) = number_pair(value, "cut=TIME[:LENGTH]", fault_number);
      if (!(faults.cut_length > 0)) throw UserError("--fault: cut=TIME:LENGTH needs a positive LENGTH");
    } else if (key == "cut-every") {
      std::tie(faults.cut_every, faults.cut_length) = number_pair(value, "cut-every=MEAN:LENGTH", fault_number);
      if (!(faults.cut_every > 0 && faults.cut_length > 0))
        throw UserError("--fault: cut-every=MEAN:LENGTH needs a positive MEAN and LENGTH");
    } else if (key == "delay-every") {
      std::tie(faults.hold_every, faults.hold_length) = number_pair(value, "delay-every=MEAN:LENGTH", fault_number);
      if (!(faults.hold_every > 0 && faults.hold_length > 0))
        throw UserError("--fault: delay-every=MEAN:LENGTH needs a positive MEAN and LENGTH");
    } else if (key == "gap") {
      std::tie(faults.gap_at, faults.gap_length) = number_pair(value, "gap=TIME:LENGTH", fault_number);
    } else if (key == "seed") {
      const double seed = fault_number(value);
      if (!(seed >= 0 && seed < 1.8e19) || seed != std::floor(seed))
        throw UserError("--fault: seed=N needs a non-negative integer");
      faults.seed = static_cast<std::uint64_t>(seed);
    } else if (key == "stuck") {
      // stuck=CHANNEL:VALUE[@TIME]
      const auto colon = value.find(':');
      if (colon == std::string::npos) throw UserError("--fault: stuck=CHANNEL:VALUE[@TIME]");
      const auto at = value.find('@', colon);
      faults.stuck_channel = static_cast<int>(fault_number(value.substr(0, colon)));
      faults.stuck_value =
          fault_number(value.substr(colon + 1, at == std::string::npos ? std::string::npos : at - colon - 1));
      if (at != std::string::npos) faults.stuck_after = fault_number(value.substr(at + 1));
    } else {
      throw UserError("--fault: unknown fault '" + key + "'" +
                      did_you_mean(key, {"drop", "corrupt", "duplicate", "delay", "delay-every", "cut", "cut-every",
                                         "gap", "stuck", "seed"}));
    }
  }
  for (double p : {faults.drop, faults.corrupt, faults.duplicate})
    if (!(p >= 0 && p <= 1)) throw UserError("--fault: a probability must lie in [0, 1]");
  if (!(faults.delay >= 0)) throw UserError("--fault: delay=S must not be negative");
  if (faults.cut_every > 0 && faults.cut_after >= 0)
    throw UserError("--fault: give either cut=TIME[:LENGTH] or cut-every=MEAN:LENGTH, not both");
  return faults;
}

std::uint64_t FaultRandom::next() {
  state_ ^= state_ << 13;
  state_ ^= state_ >> 7;
  state_ ^= state_ << 17;
  return state_;
}

FaultWindow FaultWindow::once(double at, double length) {
  FaultWindow window;
  window.kind_ = Kind::kOnce;
  window.start_ = at;
  window.end_ = length > 0 ? at + length : std::numeric_limits<double>::infinity();
  return window;
}

FaultWindow FaultWindow::recurring(double every, double length) {
  FaultWindow window;
  window.kind_ = Kind::kRecurring;
  window.every_ = every;
  window.length_ = length;
  return window;
}

bool FaultWindow::active(double time, FaultRandom& random) {
  if (kind_ == Kind::kNone) return false;
  if (kind_ == Kind::kOnce) {
    const bool on = time >= start_ && time < end_;
    if (on && !on_) ++begun_;
    on_ = on;
    return on;
  }
  auto quiet = [&] { return -every_ * std::log(1.0 - random.uniform()); };  // exponential, mean `every`
  if (!scheduled_) {
    start_ = time + quiet();
    scheduled_ = true;
  }
  if (on_ && time >= end_) {
    on_ = false;
    start_ = end_ + quiet();
  }
  if (!on_ && time >= start_) {
    // Opened at the time it is first seen, so a stalled caller never skips a whole window.
    on_ = true;
    ++begun_;
    start_ = time;
    end_ = time + length_;
  }
  return on_;
}

}  // namespace rigflow::hwio
