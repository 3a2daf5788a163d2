#include "blocks/continuous/integrator.h"

#include <cmath>

namespace rigflow {

Integrator::Integrator(const Eigen::VectorXd& x0, double lower, double upper)
    : width_(static_cast<int>(x0.size())), lower_(lower), upper_(upper),
      limited_(std::isfinite(lower) || std::isfinite(upper)) {
  if (width_ == 0) throw std::invalid_argument("'x0' must have at least one element");
  if (!(lower < upper)) throw std::invalid_argument("'lower' must be below 'upper'");
  for (int i = 0; i < width_; ++i)
    if (x0[i] < lower || x0[i] > upper) throw std::invalid_argument("'x0' lies outside [lower, upper]");
  declare_input("in", width_);
  declare_output("out", width_, Feedthrough::kNone);
  declare_continuous_state(x0);
  if (limited_) {
    declare_zero_crossings(2 * width_);
    declare_modes(width_);
  }
}

void Integrator::calc_outputs(const Context& context) const {
  const double* x = context.state();
  double* out = context.output(0);
  for (int i = 0; i < width_; ++i) out[i] = x[i];
}

void Integrator::calc_derivatives(const Context& context) const {
  const double* in = context.input(0);
  double* dx = context.derivative();
  if (!limited_) {
    for (int i = 0; i < width_; ++i) dx[i] = in[i];
    return;
  }
  const int* mode = context.modes();
  for (int i = 0; i < width_; ++i) dx[i] = mode[i] == kFree ? in[i] : 0.0;
}

void Integrator::calc_zero_crossings(const Context& context) const {
  const double* x = context.state();
  const double* in = context.input(0);
  const int* mode = context.modes();
  double* z = context.zero_crossings();
  for (int i = 0; i < width_; ++i) {
    double* zi = z + 2 * i;
    switch (mode[i]) {
      case kFree:  // positive inside the limits
        zi[0] = std::isfinite(lower_) ? x[i] - lower_ : 1.0;
        zi[1] = std::isfinite(upper_) ? upper_ - x[i] : 1.0;
        break;
      case kAtUpper:  // leaves when the input turns negative
        zi[0] = 1.0;
        zi[1] = in[i];
        break;
      default:  // kAtLower: leaves when the input turns positive
        zi[0] = -in[i];
        zi[1] = 1.0;
        break;
    }
  }
}

void Integrator::update_modes(const Context& context) const {
  if (!limited_) return;
  double* x = context.reset_state();
  const double* in = context.input(0);
  int* mode = context.modes();
  // The root is located to solver tolerance: a state a hair past a limit is put back on it.
  const double tolerance = 1e-9 * std::max(1.0, std::max(std::abs(lower_), std::abs(upper_)));
  for (int i = 0; i < width_; ++i) {
    if (x[i] >= upper_ - tolerance && in[i] > 0) {
      mode[i] = kAtUpper;
      x[i] = upper_;
    } else if (x[i] <= lower_ + tolerance && in[i] < 0) {
      mode[i] = kAtLower;
      x[i] = lower_;
    } else {
      mode[i] = kFree;
      x[i] = std::min(std::max(x[i], lower_), upper_);
    }
  }
}

std::optional<BlockJacobianPattern> Integrator::jacobian_pattern() const {
  BlockJacobianPattern pattern;
  add_diagonal(pattern.output_state, width_);
  add_diagonal(pattern.derivative_input, width_);
  return pattern;
}

void Integrator::calc_jacobian(const Context& context, BlockJacobianValues& values) const {
  for (int i = 0; i < width_; ++i) {
    values.output_state[i] = 1.0;
    values.derivative_input[i] = !limited_ || context.modes()[i] == kFree ? 1.0 : 0.0;
  }
}

void register_integrator(BlockRegistry& registry) {
  const double inf = std::numeric_limits<double>::infinity();
  registry.add({"integrator", "continuous", "Integrates its input; optionally held between limits.",
                {{"in", "n", "the rate"}}, {{"out", "n", "the integral"}},
                {{"x0", "vector", "0", "initial value; its length sets the width n", "inherited"},
                 {"lower", "number", "-inf", "lower limit (optional)", "inherited"},
                 {"upper", "number", "+inf", "upper limit (optional)", "inherited"}},
                "dx/dt = in, held at a limit while in pushes outward", UnitFlow::kIntegrate},
               [inf](const BlockParameters& p) {
                 p.require_alike({"x0", "lower", "upper"});
                 return std::make_unique<Integrator>(p.vector("x0", Eigen::VectorXd::Zero(1)), p.number("lower", -inf),
                                                     p.number("upper", inf));
               });
}

}  // namespace rigflow
