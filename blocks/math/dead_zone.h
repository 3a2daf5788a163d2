// dead_zone: zero inside the band [start, end], the input shifted to the band edge outside it.
//   inputs: in (width n: the length of a vector band edge, else inherited)
//   outputs: out (n)
//   parameters: start, end (scalars or vectors of length n; start <= end)
//   equation: out[i] = in[i] - start[i] if in[i] < start[i]; in[i] - end[i] if in[i] > end[i];
//             0 otherwise
//   modes (one per element): dead, below, above — chosen by update_modes and frozen while
//   integrating, so the right-hand side is smooth between events.
//   zero crossings (two per element): in[i] - start[i], in[i] - end[i], located exactly.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "blocks/math/elementwise_limits.h"
#include "framework/registry.h"

namespace rigflow {

class DeadZone : public Block {
 public:
  DeadZone(const Eigen::VectorXd& start, const Eigen::VectorXd& end);
  std::string type_name() const override { return "dead_zone"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

  enum Mode { kDead = kInsideBand, kBelow = kBelowBand, kAbove = kAboveBand };

 private:
  void set_width(int width);
  Eigen::VectorXd start_, end_;  // as given, then one per element once the width is known
};

void register_dead_zone(BlockRegistry& registry);

}  // namespace rigflow
