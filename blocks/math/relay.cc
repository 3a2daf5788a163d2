#include "blocks/math/relay.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

Relay::Relay(double on_point, double off_point, double on_value, double off_value)
    : on_point_(on_point), off_point_(off_point) {
  if (!(std::isfinite(on_point) && std::isfinite(off_point)))
    throw std::invalid_argument("'on_point' and 'off_point' must be finite");
  if (off_point > on_point)
    throw std::invalid_argument("'off_point' must not exceed 'on_point' (a relay's hysteresis runs that way)");
  on_value_ = declare_parameter("on_value", Eigen::VectorXd::Constant(1, on_value), /*tunable=*/true);
  off_value_ = declare_parameter("off_value", Eigen::VectorXd::Constant(1, off_value), /*tunable=*/true);
  declare_input("in");
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
}

void Relay::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  declare_zero_crossings(2 * inputs()[0].width);
  declare_modes(inputs()[0].width);
}

void Relay::calc_outputs(const Context& context) const {
  const int* mode = context.modes();
  double* out = context.output(0);
  const double on = context.parameter(on_value_)[0], off = context.parameter(off_value_)[0];
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) out[i] = mode[i] == kOn ? on : off;
}

void Relay::calc_zero_crossings(const Context& context) const {
  const double* in = context.input(0);
  const int* mode = context.modes();
  double* z = context.zero_crossings();
  const int n = outputs()[0].width;
  // Only the crossing that can switch the relay from its present state is live; the other holds
  // a constant of the sign it has on the live side. The input turns back right after a switching
  // (that is what a relay in a loop does), and a live in - on_point would then cross again at
  // once, in the direction that changes nothing.
  for (int i = 0; i < n; ++i) {
    z[2 * i] = mode[i] == kOff ? in[i] - on_point_ : 1.0;
    z[2 * i + 1] = mode[i] == kOn ? in[i] - off_point_ : -1.0;
  }
}

void Relay::update_modes(const Context& context) const {
  const double* in = context.input(0);
  int* mode = context.modes();
  const int n = outputs()[0].width;
  // Strictly past a point decides; exactly on one the state stands (an event that stopped the
  // solver there has already set it from the crossing's direction).
  for (int i = 0; i < n; ++i) {
    if (in[i] > on_point_) mode[i] = kOn;
    else if (in[i] < off_point_) mode[i] = kOff;
  }
}

void Relay::on_zero_crossing(const Context& context, int index, int direction) const {
  int& mode = context.modes()[index / 2];
  if (index % 2 == 0 && direction > 0) mode = kOn;
  if (index % 2 == 1 && direction < 0) mode = kOff;
}

void register_relay(BlockRegistry& registry) {
  registry.add({"relay", "math",
                "On/off with hysteresis: on above on_point, off below off_point, unchanged between; switchings located exactly.",
                {{"in", "inherited", "the signal compared with the two points"}},
                {{"out", "width of in", "on_value or off_value, per element"}},
                {{"on_point", "number", "0", "the relay turns on when the input rises past it", "inherited"},
                 {"off_point", "number", "0", "the relay turns off when the input falls past it (at most on_point)",
                  "inherited"},
                 {"on_value", "number", "1", "output while on", "inherited"},
                 {"off_value", "number", "0", "output while off", "inherited"}},
                "out = on_value after in rises past on_point, off_value after it falls past off_point, per element",
                UnitFlow::kFromParameter, "on_value, off_value"},
               [](const BlockParameters& p) {
                 p.require_alike({"on_point", "off_point"});
                 p.require_alike({"on_value", "off_value"});
                 const double on_point = p.number("on_point", 0.0), off_point = p.number("off_point", 0.0);
                 if (off_point > on_point) p.fail("off_point", "'off_point' must not exceed 'on_point'");
                 return std::make_unique<Relay>(on_point, off_point, p.number("on_value", 1.0),
                                                p.number("off_value", 0.0));
               });
}

}  // namespace rigflow
