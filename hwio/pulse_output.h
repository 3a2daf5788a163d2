// Servo-style pulse outputs: a command becomes a pulse width, quantised to the timer's
// resolution, applied one sample late (offline; on the rig: output = input).
//
// esc_output: a propeller's electronic speed controller.
//   inputs: throttle (command, 0..1)          outputs: applied (throttle reaching the ESC, 0..1)
//   parameters: min_pulse (s, default 1 ms), max_pulse (s, default 2 ms),
//               resolution (s, default 1 us), period (s)
//   equations: raw_k = round((min_pulse + clamp(throttle, 0, 1) (max_pulse - min_pulse)) / resolution)
//              applied = (raw_{k-1} resolution - min_pulse) / (max_pulse - min_pulse)
//
// steering_output: a steering servo.
//   inputs: angle (command, rad)              outputs: applied (rad)
//   parameters: limit (rad, > 0: travel +-limit), center_pulse (s, default 1.5 ms),
//               pulse_per_radian (s/rad, default 0.5 ms / (pi/4)), resolution (s, default 1 us), period (s)
//   equations: raw_k = round((center_pulse + clamp(angle, -limit, limit) pulse_per_radian) / resolution)
//              applied = (raw_{k-1} resolution - center_pulse) / pulse_per_radian
#pragma once

#include "hwio/hardware_block.h"

namespace rigflow::hwio {

// Common part: command -> clamp -> pulse = base + command * gain -> ticks of `resolution`.
class PulseOutput : public HardwareBlock {
 public:
  PulseOutput(std::string type, const std::string& input, double lower, double upper, double base, double gain,
              double resolution, double period, Placement placement);
  std::string type_name() const override { return type_; }
  void calc_outputs(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;

 private:
  std::string type_;
  double lower_, upper_, base_, gain_, resolution_;
};

std::unique_ptr<PulseOutput> make_esc_output(double min_pulse, double max_pulse, double resolution, double period, Placement placement = Placement::kModel);
std::unique_ptr<PulseOutput> make_steering_output(double limit, double center_pulse, double pulse_per_radian,
                                                  double resolution, double period, Placement placement = Placement::kModel);

void register_esc_output(BlockRegistry& registry);
void register_steering_output(BlockRegistry& registry);

}  // namespace rigflow::hwio
