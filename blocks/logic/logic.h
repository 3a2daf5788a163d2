// logic: a logical operator on its inputs, element by element; an input is true where it is
// nonzero.
//   inputs: in0, in1, ... (`inputs: N` >= 2, one inherited width n) — `not` has one, in
//   outputs: out (n), 1 (true) or 0 (false), dimensionless
//   parameters: operator: and | or | not | xor | nand | nor, inputs: N (default 2; 1 for not)
//   equation: and: all true; or: any true; xor: an odd number true; nand, nor: not and, not or;
//   not: in == 0
//   no modes or zero crossings: an input's truth changes only where the input jumps to or from
//   zero (a relational's or a step's output, at their own events) or passes through zero for an
//   instant; a continuous input that passes through zero is nonzero just before and just after.
#pragma once

#include <string>
#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Logic : public Block {
 public:
  enum class Operator { kAnd, kOr, kNot, kXor, kNand, kNor };
  Logic(Operator op, int inputs);
  std::string type_name() const override { return "logic"; }
  void calc_outputs(const Context& context) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

  // The operator named by `text` ("and", "nor", ...); false if there is none.
  static bool parse_operator(const std::string& text, Operator& op);

 private:
  Operator op_;
  int num_inputs_;
};

void register_logic(BlockRegistry& registry);

}  // namespace rigflow
