// product: multiplies and divides its inputs element by element.
//   inputs: in0, in1, ... one per character of `ops` (inherited widths: all equal, except that
//           a width-1 input is applied to every element)
//   outputs: out (the largest input width)
//   parameters: ops (string of * and /, default "**"); a leading / gives a reciprocal
//   equation: out[k] = in0[k]^e0 * in1[k]^e1 * ...  with e_i = +1 for *, -1 for /
// A division by zero yields an infinite output, which the simulator reports as a non-finite
// signal with its time.
#pragma once

#include <string>
#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Product : public Block {
 public:
  explicit Product(const std::string& ops);
  std::string type_name() const override { return "product"; }
  void calc_outputs(const Context& context) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

 private:
  std::vector<bool> divides_;     // per input: true for '/'
  std::vector<int> input_widths_;  // resolved widths (1 means broadcast)
};

void register_product(BlockRegistry& registry);

}  // namespace rigflow
