#include "blocks/math/rate_limiter.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

RateLimiter::RateLimiter(double rising, double falling, double time_constant, double initial)
    : time_constant_(time_constant), initial_(initial) {
  if (!(std::isfinite(rising) && rising > 0.0)) throw std::invalid_argument("'rising' must be positive");
  if (!(std::isfinite(falling) && falling < 0.0)) throw std::invalid_argument("'falling' must be negative");
  if (!(std::isfinite(time_constant) && time_constant > 0.0))
    throw std::invalid_argument("'time_constant' must be positive");
  if (!std::isfinite(initial)) throw std::invalid_argument("'initial' must be finite");
  rising_ = declare_parameter("rising", Eigen::VectorXd::Constant(1, rising), /*tunable=*/true);
  falling_ = declare_parameter("falling", Eigen::VectorXd::Constant(1, falling), /*tunable=*/true);
  declare_input("in");
  declare_output("out", kInheritedWidth, Feedthrough::kNone);  // the output is the state
}

void RateLimiter::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  const int n = inputs()[0].width;
  declare_continuous_state(Eigen::VectorXd::Constant(n, initial_));
  declare_zero_crossings(2 * n);
  declare_modes(n);
}

double RateLimiter::catch_up_slope(const Context& context, int i) const {
  return (context.input(0)[i] - context.state()[i]) / time_constant_;
}

void RateLimiter::calc_outputs(const Context& context) const {
  const double* y = context.state();
  double* out = context.output(0);
  for (int i = 0; i < outputs()[0].width; ++i) out[i] = y[i];
}

void RateLimiter::calc_derivatives(const Context& context) const {
  const int* mode = context.modes();
  double* dy = context.derivative();
  const double rising = context.parameter(rising_)[0], falling = context.parameter(falling_)[0];
  for (int i = 0; i < outputs()[0].width; ++i) {
    if (mode[i] == kRising) dy[i] = rising;
    else if (mode[i] == kFalling) dy[i] = falling;
    else dy[i] = catch_up_slope(context, i);
  }
}

void RateLimiter::calc_zero_crossings(const Context& context) const {
  double* z = context.zero_crossings();
  const double rising = context.parameter(rising_)[0], falling = context.parameter(falling_)[0];
  for (int i = 0; i < outputs()[0].width; ++i) {
    const double v = catch_up_slope(context, i);
    z[2 * i] = v - rising;
    z[2 * i + 1] = v - falling;
  }
}

void RateLimiter::update_modes(const Context& context) const {
  int* mode = context.modes();
  const double rising = context.parameter(rising_)[0], falling = context.parameter(falling_)[0];
  // Strictly past a limit decides; exactly on one the mode stands (an event that stopped the
  // solver there has already set it from the crossing's direction).
  for (int i = 0; i < outputs()[0].width; ++i) {
    const double v = catch_up_slope(context, i);
    if (v > rising) mode[i] = kRising;
    else if (v < falling) mode[i] = kFalling;
    else if (v < rising && v > falling) mode[i] = kTracking;
  }
}

void RateLimiter::on_zero_crossing(const Context& context, int index, int direction) const {
  int& mode = context.modes()[index / 2];
  const bool rising_limit = index % 2 == 0;
  // Into a limit when v leaves the band, back to tracking when it returns.
  if (rising_limit) mode = direction > 0 ? kRising : kTracking;
  else mode = direction < 0 ? kFalling : kTracking;
}

void register_rate_limiter(BlockRegistry& registry) {
  registry.add(
      {"rate_limiter", "math",
       "Limits how fast the output may rise and fall; where a limit engages and releases is located exactly.",
       {{"in", "inherited", "the signal to follow"}},
       {{"out", "width of in", "the rate-limited signal (a state: no direct feedthrough)"}},
       {{"rising", "number (per s)", "", "the fastest rise, in the input's unit per second (required, > 0)", "any"},
        {"falling", "number (per s)", "-rising", "the fastest fall, in the input's unit per second (< 0)", "any"},
        {"time_constant", "number (s)", "0.001",
         "while within the limits the output follows the input as a first-order lag of this time constant", "s"},
        {"initial", "number", "0", "the output at the start", "inherited"}},
       "v = (in - out) / time_constant; out' = rising if v > rising, falling if v < falling, else v",
       UnitFlow::kSameAsInputs},
      [](const BlockParameters& p) {
        if (!p.has("rising")) p.fail("rising", "'rising' is required: the fastest rise per second");
        const double rising = p.number("rising", 0.0);
        if (!(rising > 0.0)) p.fail("rising", "'rising' must be positive");
        const double falling = p.number("falling", -rising);
        if (!(falling < 0.0)) p.fail("falling", "'falling' must be negative (a fall per second)");
        const double time_constant = p.number("time_constant", 0.001);
        if (!(time_constant > 0.0)) p.fail("time_constant", "'time_constant' must be positive");
        return std::make_unique<RateLimiter>(rising, falling, time_constant, p.number("initial", 0.0));
      });
}

}  // namespace rigflow
