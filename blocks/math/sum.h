// sum: adds and subtracts its inputs element by element.
//   inputs: in0, in1, ... one per sign (all of one width, inherited from in0)
//   outputs: out (same width)
//   parameters: signs (string of + and -, e.g. "+-")
//   equation: out = s0*in0 + s1*in1 + ...
#pragma once

#include <string>
#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Sum : public Block {
 public:
  explicit Sum(const std::string& signs);
  std::string type_name() const override { return "sum"; }
  void calc_outputs(const Context& context) const override;
  // out[i] on in0[i], in1[i], ...
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

 private:
  std::vector<double> signs_;
};

void register_sum(BlockRegistry& registry);

}  // namespace rigflow
