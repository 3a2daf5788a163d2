#include "blocks/math/abs.h"

namespace rigflow {

Abs::Abs() {
  declare_input("in", kInheritedWidth);
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
}

void Abs::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  declare_zero_crossings(inputs()[0].width);
  declare_modes(inputs()[0].width);
}

void Abs::calc_outputs(const Context& context) const {
  const double* in = context.input(0);
  const int* mode = context.modes();
  double* out = context.output(0);
  const int n = outputs()[0].width;
  // The frozen mode decides the sign (see the header); std::abs would put a kink inside a step.
  for (int i = 0; i < n; ++i) out[i] = mode[i] == kNegative ? -in[i] : in[i];
}

void Abs::calc_zero_crossings(const Context& context) const {
  const double* in = context.input(0);
  double* z = context.zero_crossings();
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) z[i] = in[i];
}

void Abs::update_modes(const Context& context) const {
  const double* in = context.input(0);
  int* mode = context.modes();
  const int n = outputs()[0].width;
  // Exactly at zero the current mode stands; the crossing's direction decides (on_zero_crossing).
  for (int i = 0; i < n; ++i)
    if (in[i] != 0.0) mode[i] = in[i] < 0.0 ? kNegative : kNonNegative;
}

void Abs::on_zero_crossing(const Context& context, int index, int direction) const {
  context.modes()[index] = direction < 0 ? kNegative : kNonNegative;
}

void register_abs(BlockRegistry& registry) {
  registry.add({"abs", "math", "Absolute value of each element; the kink at zero is located exactly.",
                {{"in", "inherited", "input"}},
                {{"out", "width of in", "|in|"}},
                {},
                "out = |in|, per element"},
               [](const BlockParameters&) { return std::make_unique<Abs>(); });
}

}  // namespace rigflow
