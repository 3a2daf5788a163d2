// saturation: clips each element of its input to [lower, upper].
//   inputs: in (width n: the length of a vector limit, else inherited)
//   outputs: out (n)
//   parameters: lower, upper (scalars or vectors of length n; lower <= upper)
//   equation: out[i] = lower[i] if in[i] < lower[i]; upper[i] if in[i] > upper[i]; in[i] otherwise
//   modes (one per element): linear, below, above — chosen by update_modes and frozen while
//   integrating, so the right-hand side is smooth between events.
//   zero crossings (two per element): in[i] - lower[i], in[i] - upper[i]; the corners are
//   located exactly by the solver's root finder.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "blocks/math/elementwise_limits.h"
#include "framework/registry.h"

namespace rigflow {

class Saturation : public Block {
 public:
  Saturation(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  std::string type_name() const override { return "saturation"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;
  // Element on element: 1 in the linear mode, 0 while clipped (the mode is frozen in a step).
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;

  enum Mode { kLinear = kInsideBand, kBelow = kBelowBand, kAbove = kAboveBand };

 private:
  void set_width(int width);
  Eigen::VectorXd lower_, upper_;  // as given, then one per element once the width is known
};

void register_saturation(BlockRegistry& registry);

}  // namespace rigflow
