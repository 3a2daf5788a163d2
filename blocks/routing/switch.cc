#include "blocks/routing/switch.h"

#include <cmath>
#include <stdexcept>

#include "blocks/math/crossing_side.h"

namespace rigflow {

Switch::Switch(Criterion criterion, double threshold) : criterion_(criterion), threshold_(threshold) {
  if (!std::isfinite(threshold)) throw std::invalid_argument("'threshold' must be finite");
  declare_input("in1", kInheritedWidth);
  declare_input("control", kInheritedWidth);
  declare_input("in2", kInheritedWidth);
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
}

void Switch::resolve_widths(const std::vector<int>& input_widths) {
  if (input_widths[kIn1] != input_widths[kIn2])
    throw std::invalid_argument("in1 and in2 of a switch must have one width: in1 has " +
                                std::to_string(input_widths[kIn1]) + ", in2 has " + std::to_string(input_widths[kIn2]));
  if (input_widths[kControl] != 1 && input_widths[kControl] != input_widths[kIn1])
    throw std::invalid_argument("the control of a switch must have width 1 or the width of in1 (" +
                                std::to_string(input_widths[kIn1]) + "), not " +
                                std::to_string(input_widths[kControl]));
  Block::resolve_widths(input_widths);
  declare_zero_crossings(inputs()[kControl].width);
  declare_modes(inputs()[kControl].width);
}

void Switch::calc_outputs(const Context& context) const {
  const double* in1 = context.input(kIn1);
  const double* in2 = context.input(kIn2);
  const int* mode = context.modes();
  double* out = context.output(0);
  const int n = outputs()[0].width;
  const bool per_element = inputs()[kControl].width > 1;
  for (int i = 0; i < n; ++i) {
    const int side = mode[per_element ? i : 0];  // frozen: the choice only changes at an event
    const bool pass_first = criterion_ == Criterion::kGreaterEqual ? side >= 0
                            : criterion_ == Criterion::kGreater    ? side > 0
                                                                   : side != 0;
    out[i] = pass_first ? in1[i] : in2[i];
  }
}

void Switch::calc_zero_crossings(const Context& context) const {
  const double* control = context.input(kControl);
  const int* mode = context.modes();
  double* z = context.zero_crossings();
  const int n = inputs()[kControl].width;
  for (int i = 0; i < n; ++i) z[i] = side_crossing(control[i] - threshold_, mode[i]);
}

void Switch::update_modes(const Context& context) const {
  const double* control = context.input(kControl);
  int* mode = context.modes();
  const int n = inputs()[kControl].width;
  for (int i = 0; i < n; ++i) mode[i] = side_of(control[i] - threshold_, mode[i]);
}

void register_switch(BlockRegistry& registry) {
  registry.add({"switch", "routing",
                "Passes in1 while the control meets the criterion against the threshold, else in2; the switch-overs are located exactly.",
                {{"in1", "inherited", "passed while the criterion holds"},
                 {"control", "1, or the width of in1", "compared with the threshold (per element if a vector)"},
                 {"in2", "width of in1", "passed otherwise"}},
                {{"out", "width of in1", "in1 or in2"}},
                {{"criterion", "one of: >=, >, !=", ">=", "control >= threshold, control > threshold or control != threshold",
                  "none"},
                 {"threshold", "number", "0", "what the control is compared with", "inherited"}},
                "out = in1 if control CRITERION threshold, else in2 (per element for a vector control)"},
               [](const BlockParameters& p) {
                 const std::string text = p.text("criterion", ">=");
                 Switch::Criterion criterion = Switch::Criterion::kGreaterEqual;
                 if (text == ">") criterion = Switch::Criterion::kGreater;
                 else if (text == "!=") criterion = Switch::Criterion::kNotEqual;
                 else if (text != ">=") p.fail("criterion", "'criterion' must be one of >=, >, !=, got '" + text + "'");
                 return std::make_unique<Switch>(criterion, p.number("threshold", 0.0));
               });
}

}  // namespace rigflow
