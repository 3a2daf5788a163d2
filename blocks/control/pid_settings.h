// What a pid block is told, shared by its continuous and discrete forms (pid.h, discrete_pid.h).
//
// Parallel form with setpoint weights b, c and a first-order filter N on the derivative:
//   e = r - y,  P = Kp (b r - y),  I = integral of Ki e,  D = Kd N s / (s + N) applied to (c r - y)
//   v = P + I + D, u = min(max(v, lower), upper)
// Anti-windup, while u differs from v:
//   back_calculation: the integrator also gets Kb (u - v)
//   clamping:         the integrator stops while v is past a limit and Ki e pushes it further
// Tracking (bumpless transfer): with `tracking: true` an input `track` takes the command actually
// applied, and the integrator also gets Kt (track - u), so u follows it while another controller
// (or a limit outside the block) is in charge.
#pragma once

#include <limits>

#include "framework/block.h"

namespace rigflow {

enum class AntiWindup { kNone, kBackCalculation, kClamping };
// How a discrete pid replaces s (sample period T): forward Euler (z - 1)/T, backward Euler
// (z - 1)/(z T), Tustin 2 (z - 1)/(T (z + 1)). `weight` is the share of the new sample in each
// step: 0, 1 and 1/2.
enum class DiscreteMethod { kForwardEuler, kBackwardEuler, kTustin };

struct PidSettings {
  double Kp = 1.0, Ki = 0.0, Kd = 0.0;
  double N = 100.0;  // derivative filter, rad/s
  double b = 1.0, c = 1.0;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  AntiWindup anti_windup = AntiWindup::kNone;
  double Kb = 1.0;  // back-calculation gain, 1/s
  bool tracking = false;
  double Kt = 1.0;  // tracking gain, 1/s
  double initial_integral = 0.0;
  double period = 0.0;  // 0: continuous
  DiscreteMethod integrator_method = DiscreteMethod::kForwardEuler;
  DiscreteMethod filter_method = DiscreteMethod::kForwardEuler;

  bool limited() const { return lower > -std::numeric_limits<double>::infinity() || upper < std::numeric_limits<double>::infinity(); }
  bool has_derivative() const { return Kd != 0.0; }
};

inline double new_sample_weight(DiscreteMethod method) {
  return method == DiscreteMethod::kForwardEuler ? 0.0 : method == DiscreteMethod::kBackwardEuler ? 1.0 : 0.5;
}

// Throws std::invalid_argument naming the parameter at fault.
void check_pid_settings(const PidSettings& settings);

// What both forms declare: the tunable gains Kp, Ki, Kd, the inputs r, y (and track) and the
// output u, which depends directly on r and y but not on track.
class PidBase : public Block {
 public:
  std::string type_name() const override { return "pid"; }
  enum Port { kSetpoint = 0, kMeasurement = 1, kTrack = 2 };

 protected:
  explicit PidBase(const PidSettings& settings);
  PidSettings settings_;
  int kp_, ki_, kd_;  // tunable gains (parameter indices)
};

}  // namespace rigflow
