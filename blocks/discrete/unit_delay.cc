#include "blocks/discrete/unit_delay.h"

#include <stdexcept>

namespace rigflow {

UnitDelay::UnitDelay(const Eigen::VectorXd& x0, double period, double offset) : width_(static_cast<int>(x0.size())) {
  if (width_ == 0) throw std::invalid_argument("'x0' must have at least one element");
  declare_input("in", width_);
  declare_output("out", width_, Feedthrough::kNone);
  declare_discrete_state(x0);
  declare_sample_period(period, offset);
}

void UnitDelay::calc_outputs(const Context& context) const {
  const double* x = context.discrete_state();
  double* out = context.output(0);
  for (int i = 0; i < width_; ++i) out[i] = x[i];
}

void UnitDelay::update_discrete_state(const Context& context) const {
  const double* in = context.input(0);
  double* x = context.discrete_state();
  for (int i = 0; i < width_; ++i) x[i] = in[i];
}

void register_unit_delay(BlockRegistry& registry) {
  registry.add({"unit_delay", "discrete", "Delays its input by one sample period (z^-1).",
                {{"in", "n", "the signal to delay"}},
                {{"out", "n", "the input of the previous hit (x0 at the first)"}},
                {{"x0", "vector", "0", "output at the first hit; its length sets the width n", "inherited"},
                 {"period", "number (s)", "", "sample period, > 0", "s"},
                 {"offset", "number (s)", "0", "time of the first hit, in [0, period)", "s"}},
                "out[k] = x[k], x[k+1] = in[k], x[0] = x0; held between hits", UnitFlow::kSameAsInputs},
               [](const BlockParameters& p) {
                 return std::make_unique<UnitDelay>(p.vector("x0", Eigen::VectorXd::Zero(1)), p.number("period"),
                                                    p.number("offset", 0.0));
               });
}

}  // namespace rigflow
