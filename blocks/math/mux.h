// mux: stacks several inputs into one vector.
//   inputs: in0, in1, ... (widths from `widths`, or all 1 with `inputs: N`)
//   outputs: out (sum of the input widths)
//   parameters: widths (list of positive integers) or inputs (number of scalar inputs, default 2);
//               give one of them, not both
//   equation: out = [in0; in1; ...]
#pragma once

#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Mux : public Block {
 public:
  explicit Mux(const std::vector<int>& widths);
  std::string type_name() const override { return "mux"; }
  void calc_outputs(const Context& context) const override;
  // Output element e is input element e (the ports one after another).
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;
};

void register_mux(BlockRegistry& registry);

// Reads a list of port widths (`widths`) or a count of scalar ports (`count_key`) for mux and
// demux, with errors at the offending key.
std::vector<int> read_port_widths(const BlockParameters& parameters, const std::string& count_key);

}  // namespace rigflow
