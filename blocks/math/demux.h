// demux: splits one vector into consecutive parts.
//   inputs: in (sum of the output widths)
//   outputs: out0, out1, ... (widths from `widths`, or all 1 with `outputs: N`)
//   parameters: widths (list of positive integers) or outputs (number of scalar outputs,
//               default 2); give one of them, not both
//   equation: [out0; out1; ...] = in
#pragma once

#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Demux : public Block {
 public:
  explicit Demux(const std::vector<int>& widths);
  std::string type_name() const override { return "demux"; }
  void calc_outputs(const Context& context) const override;
  // Output element e is input element e (the ports one after another).
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;
};

void register_demux(BlockRegistry& registry);

}  // namespace rigflow
