#include "blocks/continuous/derivative.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

Derivative::Derivative(double time_constant, double period) : time_constant_(time_constant), period_(period) {
  if (!(std::isfinite(period) && period >= 0.0)) throw std::invalid_argument("'period' must not be negative");
  if (period == 0.0 && !(std::isfinite(time_constant) && time_constant > 0.0))
    throw std::invalid_argument("'time_constant' must be positive (the derivative's filter)");
  declare_input("in");
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
  if (period > 0.0) declare_sample_period(period);
}

void Derivative::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  const int n = inputs()[0].width;
  if (period_ > 0.0) {
    declare_discrete_state(Eigen::VectorXd::Zero(n + 1));  // previous inputs, then "has one"
  } else {
    declare_continuous_state(Eigen::VectorXd::Zero(n));
  }
}

void Derivative::calc_outputs(const Context& context) const {
  const double* in = context.input(0);
  double* out = context.output(0);
  const int n = inputs()[0].width;
  if (period_ > 0.0) {
    const double* previous = context.discrete_state();
    const bool started = previous[n] != 0.0;
    for (int i = 0; i < n; ++i) out[i] = started ? (in[i] - previous[i]) / period_ : 0.0;
    return;
  }
  const double* x = context.state();
  for (int i = 0; i < n; ++i) out[i] = (in[i] - x[i]) / time_constant_;
}

void Derivative::calc_derivatives(const Context& context) const {
  if (period_ > 0.0) return;
  const double* in = context.input(0);
  const double* x = context.state();
  double* dx = context.derivative();
  for (int i = 0; i < inputs()[0].width; ++i) dx[i] = (in[i] - x[i]) / time_constant_;
}

void Derivative::update_discrete_state(const Context& context) const {
  const double* in = context.input(0);
  double* previous = context.discrete_state();
  const int n = inputs()[0].width;
  for (int i = 0; i < n; ++i) previous[i] = in[i];
  previous[n] = 1.0;
}

void register_derivative(BlockRegistry& registry) {
  registry.add({"derivative", "continuous",
                "A filtered derivative s/(time_constant s + 1) per element; with a period, the backward difference.",
                {{"in", "inherited", "the signal to differentiate"}},
                {{"out", "width of in", "its derivative"}},
                {{"time_constant", "number (s)", "0.01", "the filter's time constant (continuous form)", "s"},
                 {"period", "number (s)", "0", "sample period of the backward difference; 0 for the continuous form", "s"}},
                "continuous: out = s/(tau s + 1) in; discrete: out[k] = (in[k] - in[k-1]) / period, 0 at the first sample"},
               [](const BlockParameters& p) {
                 const double period = p.number("period", 0.0);
                 if (period > 0.0 && p.has("time_constant"))
                   p.fail("time_constant", "the backward difference (a 'period') has no 'time_constant'");
                 return std::make_unique<Derivative>(p.number("time_constant", 0.01), period);
               });
}

}  // namespace rigflow
