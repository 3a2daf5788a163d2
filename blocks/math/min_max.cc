#include "blocks/math/min_max.h"

#include <stdexcept>

namespace rigflow {

MinMax::MinMax(Function function, int inputs) : sign_(function == Function::kMax ? 1.0 : -1.0), num_inputs_(inputs) {
  if (inputs < 1) throw std::invalid_argument("'inputs' must be at least 1");
  if (inputs == 1) {
    declare_input("in", kInheritedWidth);
    declare_output("out", 1, Feedthrough::kAll);
  } else {
    for (int i = 0; i < inputs; ++i) declare_input("in" + std::to_string(i), kInheritedWidth);
    declare_output("out", kInheritedWidth, Feedthrough::kAll);
  }
}

void MinMax::resolve_widths(const std::vector<int>& input_widths) {
  for (size_t i = 1; i < input_widths.size(); ++i)
    if (input_widths[i] != input_widths[0])
      throw std::invalid_argument("inputs of a min_max must have one width: in0 has " + std::to_string(input_widths[0]) +
                                  ", in" + std::to_string(i) + " has " + std::to_string(input_widths[i]));
  Block::resolve_widths(input_widths);
  candidates_ = num_inputs_ == 1 ? inputs()[0].width : num_inputs_;
  const int n = outputs()[0].width;
  declare_modes(n);
  declare_zero_crossings(n * candidates_);
}

void MinMax::calc_outputs(const Context& context) const {
  const int* selected = context.modes();
  double* out = context.output(0);
  const int n = outputs()[0].width;
  for (int e = 0; e < n; ++e) out[e] = candidate(context, e, selected[e]);
}

void MinMax::calc_zero_crossings(const Context& context) const {
  const int* selected = context.modes();
  double* z = context.zero_crossings();
  const int n = outputs()[0].width;
  for (int e = 0; e < n; ++e) {
    const double best = candidate(context, e, selected[e]);
    for (int j = 0; j < candidates_; ++j) {
      const double gain = j == selected[e] ? 0.0 : sign_ * (candidate(context, e, j) - best);
      z[e * candidates_ + j] = gain != 0.0 ? gain : -1.0;  // never exactly 0 (crossing_side.h)
    }
  }
}

void MinMax::update_modes(const Context& context) const {
  int* selected = context.modes();
  const int n = outputs()[0].width;
  for (int e = 0; e < n; ++e) {
    // Only a strictly better candidate replaces the current one, so a tie (an event stopped
    // exactly where two candidates meet) keeps the current one.
    int best = selected[e];
    for (int j = 0; j < candidates_; ++j)
      if (sign_ * (candidate(context, e, j) - candidate(context, e, best)) > 0.0) best = j;
    selected[e] = best;
  }
}

void register_min_max(BlockRegistry& registry) {
  registry.add({"min_max", "math",
                "Smallest or largest element of one input, or of several inputs element by element; the switch-overs are located exactly.",
                {{"in", "inherited", "the candidates (with inputs: 1)"},
                 {"in0, in1, ...", "inherited (all equal)", "one per candidate (with inputs: N >= 2)"}},
                {{"out", "1 (one input), else the width of the inputs", "the extreme candidate"}},
                {{"function", "one of: min, max", "", "which extreme", "none"},
                 {"inputs", "integer", "1", "number of inputs: 1 compares the elements of one input", "1"}},
                "out = min_j in[j] or max_j in[j] (one input); out[i] = min_j in_j[i] or max_j in_j[i] (several)",
                UnitFlow::kSameAsInputs},
               [](const BlockParameters& p) {
                 const std::string function = p.text("function");
                 if (function != "min" && function != "max")
                   p.fail("function", "'function' must be min or max, got '" + function + "'");
                 const int inputs = p.integer("inputs", 1);
                 if (inputs < 1 || inputs > 1000) p.fail("inputs", "'inputs' must be between 1 and 1000");
                 return std::make_unique<MinMax>(function == "max" ? MinMax::Function::kMax : MinMax::Function::kMin, inputs);
               });
}

}  // namespace rigflow
