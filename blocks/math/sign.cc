#include "blocks/math/sign.h"

#include "blocks/math/crossing_side.h"

namespace rigflow {

Sign::Sign() {
  declare_input("in", kInheritedWidth);
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
}

void Sign::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  declare_zero_crossings(inputs()[0].width);
  declare_modes(inputs()[0].width);
}

void Sign::calc_outputs(const Context& context) const {
  const int* mode = context.modes();
  double* out = context.output(0);
  const int n = outputs()[0].width;
  // The frozen side, not the input's sign: the output may only jump at an event.
  for (int i = 0; i < n; ++i) out[i] = static_cast<double>(mode[i]);
}

void Sign::calc_zero_crossings(const Context& context) const {
  const double* in = context.input(0);
  const int* mode = context.modes();
  double* z = context.zero_crossings();
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) z[i] = side_crossing(in[i], mode[i]);
}

void Sign::update_modes(const Context& context) const {
  const double* in = context.input(0);
  int* mode = context.modes();
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) mode[i] = side_of(in[i], mode[i]);
}

void register_sign(BlockRegistry& registry) {
  registry.add({"sign", "math", "-1, 0 or +1 per element; the jumps where an element crosses zero are located exactly.",
                {{"in", "inherited", "input"}},
                {{"out", "width of in", "the sign of each element", "1"}},
                {},
                "out = +1 (in > 0), 0 (in = 0), -1 (in < 0), per element"},
               [](const BlockParameters&) { return std::make_unique<Sign>(); });
}

}  // namespace rigflow
