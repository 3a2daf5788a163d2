#include "blocks/continuous/second_order_integrator.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

SecondOrderIntegrator::SecondOrderIntegrator(double x0, double v0, double lower, double restitution,
                                             double rest_speed)
    : lower_(lower), restitution_(restitution), rest_speed_(rest_speed), limited_(std::isfinite(lower)) {
  if (!std::isfinite(x0) || !std::isfinite(v0)) throw std::invalid_argument("'x0' and 'v0' must be finite");
  if (std::isnan(lower) || lower == std::numeric_limits<double>::infinity())
    throw std::invalid_argument("'lower' must be a number below +inf");
  if (!(restitution >= 0.0 && restitution <= 1.0))
    throw std::invalid_argument("'restitution' must lie in [0, 1]");
  if (!(rest_speed >= 0.0)) throw std::invalid_argument("'rest_speed' must not be negative");
  if (x0 < lower) throw std::invalid_argument("'x0' lies below 'lower'");
  declare_input("a", 1);
  declare_output("x", 1, Feedthrough::kNone);
  declare_output("v", 1, Feedthrough::kNone);
  declare_continuous_state((Eigen::VectorXd(2) << x0, v0).finished(), {"x", "v"});
  if (limited_) {
    declare_zero_crossings(1);
    declare_modes(1);
  }
}

void SecondOrderIntegrator::calc_outputs(const Context& context) const {
  const double* state = context.state();
  context.output(0)[0] = state[0];
  context.output(1)[0] = state[1];
}

void SecondOrderIntegrator::calc_derivatives(const Context& context) const {
  double* derivative = context.derivative();
  if (limited_ && context.modes()[0] == kResting) {
    derivative[0] = 0.0;
    derivative[1] = 0.0;
    return;
  }
  derivative[0] = context.state()[1];
  derivative[1] = context.input(0)[0];
}

void SecondOrderIntegrator::calc_zero_crossings(const Context& context) const {
  // Flying: the height above the floor (falls through zero at an impact).
  // Resting: the acceleration (rises through zero when something lifts the mass off).
  context.zero_crossings()[0] =
      context.modes()[0] == kResting ? context.input(0)[0] : context.state()[0] - lower_;
}

bool SecondOrderIntegrator::on_floor(double x) const {
  // CVODE locates the impact to within its tolerances, so "on the floor" allows a hair above it.
  return x <= lower_ + 1e-9 * std::max(1.0, std::abs(lower_));
}

void SecondOrderIntegrator::impact(double* state) const {
  state[0] = lower_;
  state[1] = -restitution_ * state[1];
}

void SecondOrderIntegrator::on_zero_crossing(const Context& context, int index, int direction) const {
  if (index != 0 || context.modes()[0] != kFlying || direction > 0) return;
  double* state = context.reset_state();
  if (state[1] < 0.0) impact(state);
}

void SecondOrderIntegrator::update_modes(const Context& context) const {
  if (!limited_) return;
  double* state = context.reset_state();
  const double acceleration = context.input(0)[0];
  // Moving down on the floor without an event (the initial state, or a fixed-step run that only
  // notices the crossing at the end of a step): this is an impact too.
  if (on_floor(state[0]) && state[1] < 0.0) impact(state);
  if (on_floor(state[0]) && state[1] < rest_speed_ && acceleration <= 0.0) {
    context.modes()[0] = kResting;
    state[0] = lower_;
    state[1] = 0.0;
  } else {
    context.modes()[0] = kFlying;
  }
}

void register_second_order_integrator(BlockRegistry& registry) {
  const double inf = std::numeric_limits<double>::infinity();
  registry.add({"second_order_integrator", "continuous",
                "A mass driven by an acceleration: position and velocity, optionally bouncing on a floor.",
                {{"a", "1", "the acceleration"}},
                {{"x", "1", "the position"}, {"v", "1", "the velocity"}},
                {{"x0", "number", "0", "initial position", "inherited"},
                 {"v0", "number", "0", "initial velocity", "inherited"},
                 {"lower", "number", "-inf", "floor: lower limit on x (optional)", "inherited"},
                 {"restitution", "number", "1", "e in [0, 1]: rebound speed / impact speed", "1"},
                 {"rest_speed", "number", "1e-3", "a rebound slower than this leaves the mass resting", "inherited"}},
                "dx/dt = v, dv/dt = a; at x = lower moving down: v <- -e v; "
                "rests on the floor once the rebound is slower than rest_speed, until a > 0"},
               [inf](const BlockParameters& p) {
                 p.require_alike({"x0", "lower"});
                 return std::make_unique<SecondOrderIntegrator>(p.number("x0", 0.0), p.number("v0", 0.0),
                                                                p.number("lower", -inf),
                                                                p.number("restitution", 1.0),
                                                                p.number("rest_speed", 1e-3));
               });
}

}  // namespace rigflow
