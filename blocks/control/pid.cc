#include "blocks/control/pid.h"

#include <cmath>
#include <stdexcept>

#include "blocks/control/discrete_pid.h"
#include "blocks/math/crossing_side.h"
#include "blocks/math/elementwise_limits.h"

namespace rigflow {

void check_pid_settings(const PidSettings& s) {
  for (double value : {s.Kp, s.Ki, s.Kd, s.b, s.c, s.Kb, s.Kt, s.initial_integral})
    if (!std::isfinite(value)) throw std::invalid_argument("the gains and weights of a pid must be finite");
  if (!(s.N > 0.0 && std::isfinite(s.N))) throw std::invalid_argument("'N' (the derivative filter) must be positive");
  if (std::isnan(s.lower) || std::isnan(s.upper) || !(s.lower < s.upper))
    throw std::invalid_argument("'lower' must be below 'upper'");
  if (s.anti_windup != AntiWindup::kNone && !s.limited())
    throw std::invalid_argument("'anti_windup' needs output limits ('lower', 'upper')");
  if (!(s.period >= 0.0 && std::isfinite(s.period))) throw std::invalid_argument("'period' must not be negative");
  // Forward Euler on the filter is unstable once the filter's pole leaves the unit circle.
  if (s.period > 0.0 && s.has_derivative() && s.filter_method == DiscreteMethod::kForwardEuler && s.N * s.period >= 2.0)
    throw std::invalid_argument("forward Euler on the derivative filter needs N * period < 2 (here " +
                                std::to_string(s.N * s.period) + "); choose backward_euler or tustin");
}

PidBase::PidBase(const PidSettings& settings) : settings_(settings) {
  check_pid_settings(settings);
  kp_ = declare_parameter("Kp", Eigen::VectorXd::Constant(1, settings.Kp), /*tunable=*/true);
  ki_ = declare_parameter("Ki", Eigen::VectorXd::Constant(1, settings.Ki), /*tunable=*/true);
  kd_ = declare_parameter("Kd", Eigen::VectorXd::Constant(1, settings.Kd), /*tunable=*/true);
  declare_input("r", 1);
  declare_input("y", 1);
  if (settings.tracking) declare_input("track", 1);
  declare_output("u", 1, std::vector<int>{kSetpoint, kMeasurement});
}

Pid::Pid(const PidSettings& settings) : PidBase(settings) {
  if (settings.period > 0.0) throw std::invalid_argument("a pid with a period is a DiscretePid");
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(settings.has_derivative() ? 2 : 1);
  x0[0] = settings.initial_integral;
  declare_continuous_state(x0, settings.has_derivative() ? std::vector<std::string>{"integral", "filter"}
                                                          : std::vector<std::string>{"integral"});
  if (settings.limited()) {
    declare_modes(2);
    declare_zero_crossings(settings.anti_windup == AntiWindup::kClamping ? 3 : 2);
  }
}

double Pid::unlimited(const Context& context) const {
  const double r = context.input(kSetpoint)[0], y = context.input(kMeasurement)[0];
  const double* x = context.state();
  double v = context.parameter(kp_)[0] * (settings_.b * r - y) + x[0];
  if (settings_.has_derivative())
    v += context.parameter(kd_)[0] * settings_.N * (settings_.c * r - y - x[1]);
  return v;
}

void Pid::calc_outputs(const Context& context) const {
  const double v = unlimited(context);
  if (!settings_.limited()) {
    context.output(0)[0] = v;
    return;
  }
  // The frozen mode picks the branch, as in saturation: smooth between the located corners.
  const int band = context.modes()[0];
  context.output(0)[0] = band == kBelowBand ? settings_.lower : band == kAboveBand ? settings_.upper : v;
}

bool Pid::integrator_clamped(const Context& context) const {
  if (settings_.anti_windup != AntiWindup::kClamping) return false;
  const int band = context.modes()[0];
  const double push = context.parameter(ki_)[0] * context.modes()[1];  // the sign of Ki e
  return (band == kAboveBand && push > 0.0) || (band == kBelowBand && push < 0.0);
}

void Pid::calc_derivatives(const Context& context) const {
  const double r = context.input(kSetpoint)[0], y = context.input(kMeasurement)[0];
  const double v = unlimited(context);
  calc_outputs(context);
  const double u = context.output(0)[0];
  double* dx = context.derivative();
  dx[0] = integrator_clamped(context) ? 0.0 : context.parameter(ki_)[0] * (r - y);
  if (settings_.anti_windup == AntiWindup::kBackCalculation) dx[0] += settings_.Kb * (u - v);
  if (settings_.tracking) dx[0] += settings_.Kt * (context.input(kTrack)[0] - u);
  if (settings_.has_derivative()) dx[1] = settings_.N * (settings_.c * r - y - context.state()[1]);
}

void Pid::calc_zero_crossings(const Context& context) const {
  if (!settings_.limited()) return;  // none declared (a BlockEvaluator asks regardless)
  const double v = unlimited(context);
  double* z = context.zero_crossings();
  z[0] = std::isfinite(settings_.lower) ? v - settings_.lower : 1.0;
  z[1] = std::isfinite(settings_.upper) ? v - settings_.upper : -1.0;
  if (settings_.anti_windup == AntiWindup::kClamping) {
    const double e = context.input(kSetpoint)[0] - context.input(kMeasurement)[0];
    z[2] = side_crossing(e, context.modes()[1]);
  }
}

void Pid::update_modes(const Context& context) const {
  if (!settings_.limited()) return;
  int* mode = context.modes();
  mode[0] = band_mode(unlimited(context), settings_.lower, settings_.upper, mode[0]);
  mode[1] = side_of(context.input(kSetpoint)[0] - context.input(kMeasurement)[0], mode[1]);
}

void Pid::on_zero_crossing(const Context& context, int index, int direction) const {
  if (index < 2) {
    context.modes()[0] = band_mode_after(index, direction);
  } else {
    const double e = context.input(kSetpoint)[0] - context.input(kMeasurement)[0];
    context.modes()[1] = side_of(e, direction > 0 ? 1 : -1);
  }
}

namespace {

DiscreteMethod discrete_method(const BlockParameters& p, const std::string& key) {
  const std::string text = p.text(key, "forward_euler");
  if (text == "forward_euler") return DiscreteMethod::kForwardEuler;
  if (text == "backward_euler") return DiscreteMethod::kBackwardEuler;
  if (text == "tustin") return DiscreteMethod::kTustin;
  p.fail(key, "'" + key + "' must be forward_euler, backward_euler or tustin, not '" + text + "'");
}

AntiWindup anti_windup(const BlockParameters& p) {
  const std::string text = p.text("anti_windup", "none");
  if (text == "none") return AntiWindup::kNone;
  if (text == "back_calculation") return AntiWindup::kBackCalculation;
  if (text == "clamping") return AntiWindup::kClamping;
  p.fail("anti_windup", "'anti_windup' must be none, back_calculation or clamping, not '" + text + "'");
}

}  // namespace

void register_pid(BlockRegistry& registry) {
  registry.add(
      {"pid", "control",
       "PID controller, parallel form: setpoint weights, a filtered derivative, output limits with anti-windup, "
       "a tracking input; continuous, or discrete with a period.",
       {{"r", "1", "setpoint"},
        {"y", "1", "measurement"},
        {"track", "1", "the command actually applied (only with tracking: true)"}},
       {{"u", "1", "the command, within [lower, upper]"}},
       {{"Kp", "number", "1", "proportional gain", "any"},
        {"Ki", "number", "0", "integral gain, 1/s times Kp's unit", "any"},
        {"Kd", "number", "0", "derivative gain, s times Kp's unit (0: no derivative)", "any"},
        {"N", "number (rad/s)", "100", "derivative filter: D = Kd N s / (s + N)", "rad/s"},
        {"b", "number", "1", "setpoint weight of the proportional term", "1"},
        {"c", "number", "1", "setpoint weight of the derivative term (0: derivative of y only)", "1"},
        {"lower", "number", "-inf", "lower output limit", "any"},
        {"upper", "number", "inf", "upper output limit", "any"},
        {"anti_windup", "one of: none, back_calculation, clamping", "none", "what the integrator does while u is limited",
         "none"},
        {"Kb", "number (1/s)", "1", "back-calculation gain", "Hz"},
        {"tracking", "boolean", "false", "adds the input `track` for bumpless transfer", "none"},
        {"Kt", "number (1/s)", "1", "tracking gain", "Hz"},
        {"initial_integral", "number", "0", "the integral term at the start", "any"},
        {"period", "number (s)", "0", "sample period; 0 for the continuous controller", "s"},
        {"integrator_method", "one of: forward_euler, backward_euler, tustin", "forward_euler",
         "discrete form only: how the integral is discretised", "none"},
        {"filter_method", "one of: forward_euler, backward_euler, tustin", "forward_euler",
         "discrete form only: how the derivative filter is discretised", "none"}},
       "e = r - y; v = Kp (b r - y) + Ki integral(e) + Kd N s/(s + N) (c r - y); u = min(max(v, lower), upper); "
       "back_calculation adds Kb (u - v) to the integrand, clamping stops it while v is past a limit and Ki e "
       "pushes further; tracking adds Kt (track - u)"},
      [](const BlockParameters& p) {
        PidSettings s;
        s.Kp = p.number("Kp", s.Kp);
        s.Ki = p.number("Ki", s.Ki);
        s.Kd = p.number("Kd", s.Kd);
        s.N = p.number("N", s.N);
        s.b = p.number("b", s.b);
        s.c = p.number("c", s.c);
        s.lower = p.number("lower", s.lower);
        s.upper = p.number("upper", s.upper);
        p.require_alike({"lower", "upper"});
        s.anti_windup = anti_windup(p);
        s.Kb = p.number("Kb", s.Kb);
        s.tracking = p.boolean("tracking", s.tracking);
        s.Kt = p.number("Kt", s.Kt);
        s.initial_integral = p.number("initial_integral", s.initial_integral);
        s.period = p.number("period", 0.0);
        s.integrator_method = discrete_method(p, "integrator_method");
        s.filter_method = discrete_method(p, "filter_method");
        if (s.period == 0.0 && (p.has("integrator_method") || p.has("filter_method")))
          p.fail(p.has("integrator_method") ? "integrator_method" : "filter_method",
                 "a discretisation method needs a 'period' (the continuous pid has none)");
        if (!(s.lower < s.upper)) p.fail("upper", "'lower' must be below 'upper'");
        if (s.anti_windup != AntiWindup::kNone && !s.limited())
          p.fail("anti_windup", "'anti_windup' needs output limits ('lower', 'upper')");
        if (s.period > 0.0) return std::unique_ptr<Block>(std::make_unique<DiscretePid>(s));
        return std::unique_ptr<Block>(std::make_unique<Pid>(s));
      });
}

}  // namespace rigflow
