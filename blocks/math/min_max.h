// min_max: the smallest or largest element.
//   inputs: in (one input, inherited width m) or in0, in1, ... (`inputs: N` >= 2, one inherited
//   width n for all)
//   outputs: out — width 1 with one input (the extreme over its elements), else n (the extreme
//   over the inputs, element by element)
//   parameters: function: min | max, inputs: N (default 1)
//   equation: out = min_j in[j] or max_j in[j] (one input); out[i] = min_j inj[i] or max_j inj[i]
//   modes (one per output element): the index of the selected candidate, frozen while
//   integrating (the output follows it smoothly); on a tie the current selection stands.
//   zero crossings (one per candidate per output element): s * (candidate - selected), with s = +1
//   for max and -1 for min; one rising through zero marks the exact time that candidate takes
//   over (an exact 0, a tie, counts as -1). The selected candidate's own function is the
//   constant -1.
#pragma once

#include <string>
#include <vector>

#include "framework/registry.h"

namespace rigflow {

class MinMax : public Block {
 public:
  enum class Function { kMin, kMax };
  MinMax(Function function, int inputs);
  std::string type_name() const override { return "min_max"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

 private:
  // Candidate j of output element e.
  double candidate(const Context& context, int e, int j) const {
    return num_inputs_ == 1 ? context.input(0)[j] : context.input(j)[e];
  }
  double sign_;  // +1 for max, -1 for min
  int num_inputs_;
  int candidates_ = 0;  // per output element
};

void register_min_max(BlockRegistry& registry);

}  // namespace rigflow
