#include "blocks/math/sum.h"

namespace rigflow {

Sum::Sum(const std::string& signs) {
  if (signs.empty()) throw std::invalid_argument("'signs' needs at least one + or -");
  for (char c : signs) {
    if (c != '+' && c != '-')
      throw std::invalid_argument("'signs' may only contain + and -, got '" + std::string(1, c) + "'");
    signs_.push_back(c == '+' ? 1.0 : -1.0);
    declare_input("in" + std::to_string(signs_.size() - 1), kInheritedWidth);
  }
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
}

void Sum::resolve_widths(const std::vector<int>& input_widths) {
  for (size_t i = 1; i < input_widths.size(); ++i)
    if (input_widths[i] != input_widths[0])
      throw std::invalid_argument("inputs of a sum must have one width: in0 has " + std::to_string(input_widths[0]) +
                                  ", in" + std::to_string(i) + " has " + std::to_string(input_widths[i]));
  Block::resolve_widths(input_widths);
}

void Sum::calc_outputs(const Context& context) const {
  double* out = context.output(0);
  const int n = outputs()[0].width;
  for (int k = 0; k < n; ++k) out[k] = 0.0;
  for (size_t i = 0; i < signs_.size(); ++i) {
    const double* in = context.input(static_cast<int>(i));
    const double s = signs_[i];
    for (int k = 0; k < n; ++k) out[k] += s * in[k];
  }
}

std::optional<BlockJacobianPattern> Sum::jacobian_pattern() const {
  BlockJacobianPattern pattern;
  const int width = outputs()[0].width;
  for (size_t port = 0; port < inputs().size(); ++port)
    add_diagonal(pattern.output_input, width, 0, static_cast<int>(port) * width);
  return pattern;
}

void Sum::calc_jacobian(const Context&, BlockJacobianValues& values) const {
  const int width = outputs()[0].width;
  for (size_t port = 0; port < signs_.size(); ++port)
    for (int i = 0; i < width; ++i) values.output_input[port * static_cast<size_t>(width) + i] = signs_[port];
}

void register_sum(BlockRegistry& registry) {
  registry.add({"sum", "math", "Adds and subtracts inputs element by element.",
                {{"in0, in1, ...", "inherited (all equal)", "one input per sign"}},
                {{"out", "width of the inputs", "the signed sum"}},
                {{"signs", "string", "++", "one + or - per input", "none"}}, "out = sum_i s_i * in_i", UnitFlow::kSameAsInputs},
               [](const BlockParameters& p) { return std::make_unique<Sum>(p.text("signs", "++")); });
}

}  // namespace rigflow
