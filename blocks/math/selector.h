// selector: picks elements of its input by index.
//   inputs: in (inherited width; every index must be below it)
//   outputs: out (one element per index)
//   parameters: indices (list of 0-based element indices; may repeat and reorder)
//   equation: out[k] = in[indices[k]]
#pragma once

#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Selector : public Block {
 public:
  explicit Selector(const std::vector<int>& indices);
  std::string type_name() const override { return "selector"; }
  void calc_outputs(const Context& context) const override;
  // out[k] on in[indices[k]].
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

 private:
  std::vector<int> indices_;
};

void register_selector(BlockRegistry& registry);

}  // namespace rigflow
