// quantizer: rounds each element of its input to a multiple of the interval q.
//   inputs: in (inherited width n)
//   outputs: out (n), in the unit of the input
//   parameters: interval q (> 0, in the unit of the input), mode: round | floor
//   equation: out[i] = q * round(in[i] / q) (ties away from zero), or q * floor(in[i] / q)
//   modes (one per element, blocks/math/levels.h): the level index k (out = k q), frozen while
//   integrating. Levels are clipped to |k| <= 1e9.
//   zero crossings (two per element): in[i] minus the lower and the upper edge of the current
//   level, so every jump between levels is located exactly.
#pragma once

#include <string>
#include <vector>

#include "blocks/math/levels.h"
#include "framework/registry.h"

namespace rigflow {

class Quantizer : public Block {
 public:
  enum class Rounding { kRound, kFloor };
  Quantizer(double interval, Rounding rounding);
  std::string type_name() const override { return "quantizer"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

 private:
  Levels levels_;
};

void register_quantizer(BlockRegistry& registry);

}  // namespace rigflow
