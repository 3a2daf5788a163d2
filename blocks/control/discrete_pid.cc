#include "blocks/control/discrete_pid.h"

#include <algorithm>
#include <stdexcept>


namespace rigflow {

DiscretePid::DiscretePid(const PidSettings& settings)
    : PidBase(settings),
      integral_weight_(new_sample_weight(settings.integrator_method)),
      filter_weight_(new_sample_weight(settings.filter_method)) {
  if (!(settings.period > 0.0)) throw std::invalid_argument("a discrete pid needs a positive 'period'");
  declare_discrete_state(Eigen::Vector2d(settings.initial_integral, 0.0));
  declare_sample_period(settings.period);
}

DiscretePid::Sample DiscretePid::sample(const Context& context) const {
  const double r = context.input(kSetpoint)[0], y = context.input(kMeasurement)[0];
  const double* s = context.discrete_state();
  const double T = settings_.period, h = settings_.N * T;
  Sample k;
  k.e = r - y;
  k.integral = s[0] + integral_weight_ * context.parameter(ki_)[0] * T * k.e;
  k.filter_input = settings_.c * r - y;
  k.filter = (s[1] + filter_weight_ * h * k.filter_input) / (1.0 + filter_weight_ * h);
  k.v = context.parameter(kp_)[0] * (settings_.b * r - y) + k.integral;
  if (settings_.has_derivative()) k.v += context.parameter(kd_)[0] * settings_.N * (k.filter_input - k.filter);
  k.u = std::clamp(k.v, settings_.lower, settings_.upper);
  return k;
}

void DiscretePid::calc_outputs(const Context& context) const { context.output(0)[0] = sample(context).u; }

void DiscretePid::update_discrete_state(const Context& context) const {
  const Sample k = sample(context);
  const double T = settings_.period, h = settings_.N * T, Ki = context.parameter(ki_)[0];
  double* s = context.discrete_state();
  const bool clamped = settings_.anti_windup == AntiWindup::kClamping &&
                       ((k.v > settings_.upper && Ki * k.e > 0.0) || (k.v < settings_.lower && Ki * k.e < 0.0));
  double next = clamped ? s[0] : k.integral + (1.0 - integral_weight_) * Ki * T * k.e;
  if (settings_.anti_windup == AntiWindup::kBackCalculation) next += settings_.Kb * T * (k.u - k.v);
  if (settings_.tracking) next += settings_.Kt * T * (context.input(kTrack)[0] - k.u);
  s[0] = next;
  s[1] = k.filter * (1.0 - (1.0 - filter_weight_) * h) + (1.0 - filter_weight_) * h * k.filter_input;
}

}  // namespace rigflow
