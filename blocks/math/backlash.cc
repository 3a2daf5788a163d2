#include "blocks/math/backlash.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

Backlash::Backlash(double width, double time_constant, double initial)
    : half_width_(width / 2), time_constant_(time_constant), initial_(initial) {
  if (!(std::isfinite(width) && width >= 0.0)) throw std::invalid_argument("'width' must not be negative");
  if (!(std::isfinite(time_constant) && time_constant > 0.0))
    throw std::invalid_argument("'time_constant' must be positive");
  if (!std::isfinite(initial)) throw std::invalid_argument("'initial' must be finite");
  declare_input("in");
  declare_output("out", kInheritedWidth, Feedthrough::kNone);  // the output is the state
}

void Backlash::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  const int n = inputs()[0].width;
  declare_continuous_state(Eigen::VectorXd::Constant(n, initial_));
  declare_zero_crossings(2 * n);
  declare_modes(n);
}

void Backlash::calc_outputs(const Context& context) const {
  const double* y = context.state();
  double* out = context.output(0);
  for (int i = 0; i < outputs()[0].width; ++i) out[i] = y[i];
}

void Backlash::calc_derivatives(const Context& context) const {
  const double* in = context.input(0);
  const double* y = context.state();
  const int* mode = context.modes();
  double* dy = context.derivative();
  for (int i = 0; i < outputs()[0].width; ++i) {
    if (mode[i] == kPushedUp) dy[i] = (in[i] - half_width_ - y[i]) / time_constant_;
    else if (mode[i] == kPushedDown) dy[i] = (in[i] + half_width_ - y[i]) / time_constant_;
    else dy[i] = 0.0;
  }
}

void Backlash::calc_zero_crossings(const Context& context) const {
  const double* in = context.input(0);
  const double* y = context.state();
  double* z = context.zero_crossings();
  for (int i = 0; i < outputs()[0].width; ++i) {
    z[2 * i] = in[i] - half_width_ - y[i];
    z[2 * i + 1] = in[i] + half_width_ - y[i];
  }
}

void Backlash::update_modes(const Context& context) const {
  const double* in = context.input(0);
  const double* y = context.state();
  int* mode = context.modes();
  // Strictly past an edge decides; exactly on one the mode stands (an event that stopped the
  // solver there has already set it from the crossing's direction).
  for (int i = 0; i < outputs()[0].width; ++i) {
    const double up = in[i] - half_width_ - y[i], down = in[i] + half_width_ - y[i];
    if (up > 0.0) mode[i] = kPushedUp;
    else if (down < 0.0) mode[i] = kPushedDown;
    else if (up < 0.0 && down > 0.0) mode[i] = kInBand;
  }
}

void Backlash::on_zero_crossing(const Context& context, int index, int direction) const {
  int& mode = context.modes()[index / 2];
  if (index % 2 == 0) mode = direction > 0 ? kPushedUp : kInBand;
  else mode = direction < 0 ? kPushedDown : kInBand;
}

void register_backlash(BlockRegistry& registry) {
  registry.add({"backlash", "math",
                "Play between input and output: the output moves only while the input pushes on an edge of the band.",
                {{"in", "inherited", "the driving signal"}},
                {{"out", "width of in", "the driven side (a state: no direct feedthrough)"}},
                {{"width", "number", "", "the width of the dead band (required, >= 0), in the input's unit",
                  "inherited"},
                 {"time_constant", "number (s)", "0.001", "how closely a pushed output follows the band's edge", "s"},
                 {"initial", "number", "0", "the output at the start", "inherited"}},
                "pushed up: out' = (in - width/2 - out) / time_constant; down: (in + width/2 - out) / time_constant; "
                "else out' = 0",
                UnitFlow::kSameAsInputs},
               [](const BlockParameters& p) {
                 if (!p.has("width")) p.fail("width", "'width' is required: the width of the dead band");
                 p.require_alike({"width", "initial"});
                 const double width = p.number("width", 0.0);
                 if (!(width >= 0.0)) p.fail("width", "'width' must not be negative");
                 const double time_constant = p.number("time_constant", 0.001);
                 if (!(time_constant > 0.0)) p.fail("time_constant", "'time_constant' must be positive");
                 return std::make_unique<Backlash>(width, time_constant, p.number("initial", 0.0));
               });
}

}  // namespace rigflow
