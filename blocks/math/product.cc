#include "blocks/math/product.h"

#include <algorithm>
#include <stdexcept>

namespace rigflow {

Product::Product(const std::string& ops) {
  if (ops.empty()) throw std::invalid_argument("'ops' needs at least one * or /");
  for (char c : ops) {
    if (c != '*' && c != '/')
      throw std::invalid_argument("'ops' may only contain * and /, got '" + std::string(1, c) + "'");
    divides_.push_back(c == '/');
    declare_input("in" + std::to_string(divides_.size() - 1), kInheritedWidth);
  }
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
}

void Product::resolve_widths(const std::vector<int>& input_widths) {
  const int width = *std::max_element(input_widths.begin(), input_widths.end());
  for (size_t i = 0; i < input_widths.size(); ++i)
    if (input_widths[i] != width && input_widths[i] != 1)
      throw std::invalid_argument("inputs of a product must have one width (or width 1): in" + std::to_string(i) +
                                  " has " + std::to_string(input_widths[i]) + ", another input has " +
                                  std::to_string(width));
  for (size_t i = 0; i < input_widths.size(); ++i) set_input_width(static_cast<int>(i), input_widths[i]);
  set_output_width(0, width);
  input_widths_ = input_widths;
}

void Product::calc_outputs(const Context& context) const {
  double* out = context.output(0);
  const int n = outputs()[0].width;
  for (int k = 0; k < n; ++k) out[k] = 1.0;
  for (size_t i = 0; i < divides_.size(); ++i) {
    const double* in = context.input(static_cast<int>(i));
    const bool broadcast = input_widths_[i] == 1;
    if (divides_[i]) {
      for (int k = 0; k < n; ++k) out[k] /= in[broadcast ? 0 : k];
    } else {
      for (int k = 0; k < n; ++k) out[k] *= in[broadcast ? 0 : k];
    }
  }
}

void register_product(BlockRegistry& registry) {
  registry.add({"product", "math", "Multiplies and divides inputs element by element.",
                {{"in0, in1, ...", "inherited (equal, or 1 to apply to every element)", "one input per op"}},
                {{"out", "largest input width", "the product"}},
                {{"ops", "string", "**", "one * or / per input", "none"}},
                "out = in0^e0 * in1^e1 * ..., e = +1 for *, -1 for /"},
               [](const BlockParameters& p) { return std::make_unique<Product>(p.text("ops", "**")); });
}

}  // namespace rigflow
