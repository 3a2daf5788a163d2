#include "blocks/routing/multiport_switch.h"

#include <algorithm>
#include <stdexcept>

namespace rigflow {

MultiportSwitch::MultiportSwitch(int inputs) {
  if (inputs < 1) throw std::invalid_argument("'inputs' must be at least 1");
  levels_.q = 1.0;
  levels_.offset = 0.5;
  levels_.min = 1;
  levels_.max = inputs;
  declare_input("control", 1);
  for (int i = 1; i <= inputs; ++i) declare_input("in" + std::to_string(i), kInheritedWidth);
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
  declare_zero_crossings(2);
  declare_modes(1);
}

void MultiportSwitch::resolve_widths(const std::vector<int>& input_widths) {
  for (size_t i = 2; i < input_widths.size(); ++i)
    if (input_widths[i] != input_widths[1])
      throw std::invalid_argument("data inputs of a multiport_switch must have one width: in1 has " +
                                  std::to_string(input_widths[1]) + ", in" + std::to_string(i) + " has " +
                                  std::to_string(input_widths[i]));
  Block::resolve_widths(input_widths);
  set_output_width(0, inputs()[1].width);
}

void MultiportSwitch::calc_outputs(const Context& context) const {
  // The frozen choice (modes start at 0, before the first settle: read in1 then).
  const int k = std::clamp(context.modes()[0], levels_.min, levels_.max);
  const double* in = context.input(k);
  double* out = context.output(0);
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) out[i] = in[i];
}

void MultiportSwitch::calc_zero_crossings(const Context& context) const {
  const int k = std::clamp(context.modes()[0], levels_.min, levels_.max);
  levels_.crossings(context.input(0)[0], k, context.zero_crossings());
}

void MultiportSwitch::update_modes(const Context& context) const {
  int* mode = context.modes();
  mode[0] = levels_.level_of(context.input(0)[0], std::clamp(mode[0], levels_.min, levels_.max));
}

void register_multiport_switch(BlockRegistry& registry) {
  registry.add({"multiport_switch", "routing",
                "Passes the data input the control chooses (one-based, rounded, clipped to 1..N); the switch-overs are located exactly.",
                {{"control", "1", "index of the input to pass, rounded to the nearest integer"},
                 {"in1, in2, ...", "inherited (all equal)", "the data inputs"}},
                {{"out", "width of the data inputs", "the chosen input"}},
                {{"inputs", "integer", "2", "number of data inputs N", "1"}},
                "out = in_k, k = min(max(round(control), 1), N) (ties away from zero)"},
               [](const BlockParameters& p) {
                 const int inputs = p.integer("inputs", 2);
                 if (inputs < 1 || inputs > 1000) p.fail("inputs", "'inputs' must be between 1 and 1000");
                 return std::make_unique<MultiportSwitch>(inputs);
               });
}

}  // namespace rigflow
