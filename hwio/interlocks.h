// The host's interlocks (docs/rig.md, "Interlocks"), on the loop thread beside the sensor
// time-out and the e-stop: the arming condition `arm_when` with its dwell, the sensors'
// `limits` while armed, and the accounting of commands the envelope clipped (`max_saturated`).
// Everything is prepared by the constructor: the checks allocate nothing, lock nothing and
// look nothing up by name, and their messages are formatted into a buffer of their own.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "blocks/control/guard_program.h"
#include "hwio/rig_file.h"

namespace rigflow::hwio {

struct ActuatorSaturation {
  std::int64_t clipped_ticks = 0;  // armed ticks whose command the envelope changed
  std::int64_t longest_run = 0;    // ticks, first to last clipped tick of a run (skipped periods count)
  std::int64_t run_start = -1;     // tick the current run began; -1: not clipped now
};

class Interlocks {
 public:
  // `period`: the loop's, in s. Throws UserError at the condition if it does not compile.
  Interlocks(const RigSpec& rig, double period);
  ~Interlocks();
  // Not armed `seconds` after the loop's first tick: a safety stop. Negative: wait for ever.
  void set_arm_timeout(double seconds);

  // Every tick, with the sensors' values (rig.sensors' order) as received. Arms once arm_when
  // has held for its dwell; while armed, checks the limits and (disarm_when_lost) arm_when.
  // False: stop now, message() says why.
  bool check_sensors(std::int64_t tick, const double* sensor_values);
  bool armed() const { return armed_.load(std::memory_order_acquire); }
  // An armed tick's commands, as the diagram asked (`asked`) and as the envelope let them
  // through (`sent`). False: an actuator was clipped longer than max_saturated.
  bool account_commands(std::int64_t tick, const double* asked, const double* sent);
  const char* message() const { return message_; }

  // After the loop (these allocate).
  std::int64_t armed_at_tick() const { return armed_at_tick_; }
  std::int64_t armed_ticks() const { return armed_ticks_; }
  const std::vector<ActuatorSaturation>& saturation() const { return saturation_; }
  // "saturation: plant.V[0] clipped in 0 of 4980 armed ticks (0 %), longest run 0 ticks (0 ms)".
  std::string saturation_report() const;
  // Why arm_when does not hold for the last values checked: its weakest term and its value.
  std::string unmet_condition() const;
  bool has_condition() const { return condition_ >= 0; }

 private:
  struct Term {          // one comparison of arm_when
    int condition;       // its index in the program
    int left, right;     // expression indices
    const char* relation;
    std::string text;    // as written
    std::string left_text;
  };
  void load_values(const double* sensor_values);
  const Term& weakest_term() const;
  // "its term 'abs(theta1) < 0.05' fails: abs(theta1) = 1.2, not < 0.05"
  int describe_term(char* out, std::size_t size) const;

  const RigSpec& rig_;
  double period_;
  GuardProgram program_;
  std::unique_ptr<GuardEvaluator> evaluator_;
  int condition_ = -1;
  std::vector<int> slots_;  // per sensor: its variable slot, or -1
  std::vector<Term> terms_;
  std::vector<std::string> sensor_labels_, actuator_labels_;  // "channel 0 (plant.x[0], theta1)"
  double arm_timeout_ = -1;
  std::int64_t dwell_ticks_ = 0, max_run_ticks_ = INT64_MAX, timeout_tick_ = -1;
  std::int64_t held_since_ = -1, last_tick_ = -1, armed_at_tick_ = -1, armed_ticks_ = 0;
  std::atomic<bool> armed_{false};
  std::vector<ActuatorSaturation> saturation_;
  char message_[768] = "";
};

}  // namespace rigflow::hwio
