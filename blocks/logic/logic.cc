#include "blocks/logic/logic.h"

#include <stdexcept>

namespace rigflow {

bool Logic::parse_operator(const std::string& text, Operator& op) {
  static const std::pair<const char*, Operator> names[] = {{"and", Operator::kAnd}, {"or", Operator::kOr},
                                                           {"not", Operator::kNot}, {"xor", Operator::kXor},
                                                           {"nand", Operator::kNand}, {"nor", Operator::kNor}};
  for (const auto& [name, value] : names)
    if (text == name) {
      op = value;
      return true;
    }
  return false;
}

Logic::Logic(Operator op, int inputs) : op_(op), num_inputs_(inputs) {
  if (op == Operator::kNot) {
    if (inputs != 1) throw std::invalid_argument("'not' takes one input");
    declare_input("in", kInheritedWidth);
  } else {
    if (inputs < 2) throw std::invalid_argument("'inputs' must be at least 2");
    for (int i = 0; i < inputs; ++i) declare_input("in" + std::to_string(i), kInheritedWidth);
  }
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
}

void Logic::resolve_widths(const std::vector<int>& input_widths) {
  for (size_t i = 1; i < input_widths.size(); ++i)
    if (input_widths[i] != input_widths[0])
      throw std::invalid_argument("inputs of a logic block must have one width: in0 has " +
                                  std::to_string(input_widths[0]) + ", in" + std::to_string(i) + " has " +
                                  std::to_string(input_widths[i]));
  Block::resolve_widths(input_widths);
}

void Logic::calc_outputs(const Context& context) const {
  double* out = context.output(0);
  const int n = outputs()[0].width;
  for (int e = 0; e < n; ++e) {
    int trues = 0;
    for (int i = 0; i < num_inputs_; ++i) trues += context.input(i)[e] != 0.0 ? 1 : 0;
    bool result = false;
    switch (op_) {
      case Operator::kAnd: result = trues == num_inputs_; break;
      case Operator::kOr: result = trues > 0; break;
      case Operator::kNot: result = trues == 0; break;
      case Operator::kXor: result = trues % 2 == 1; break;
      case Operator::kNand: result = trues != num_inputs_; break;
      case Operator::kNor: result = trues == 0; break;
    }
    out[e] = result ? 1.0 : 0.0;
  }
}

void register_logic(BlockRegistry& registry) {
  registry.add({"logic", "logic",
                "Logical and, or, not, xor, nand or nor of its inputs element by element (nonzero is true): 1 or 0.",
                {{"in0, in1, ...", "inherited (all equal)", "operands, true where nonzero"},
                 {"in", "inherited", "the operand of not"}},
                {{"out", "width of the inputs", "1 (true) or 0 (false)", "1"}},
                {{"operator", "one of: and, or, not, xor, nand, nor", "", "the logical operator", "none"},
                 {"inputs", "integer", "2 (1 for not)", "number of inputs", "1"}},
                "and: all nonzero; or: any nonzero; xor: an odd number nonzero; nand = not and; nor = not or; not: in == 0; "
                "out = 1 if so, else 0, per element"},
               [](const BlockParameters& p) {
                 Logic::Operator op;
                 const std::string text = p.text("operator");
                 if (!Logic::parse_operator(text, op))
                   p.fail("operator", "'operator' must be one of and, or, not, xor, nand, nor, got '" + text + "'");
                 const bool is_not = op == Logic::Operator::kNot;
                 const int inputs = p.integer("inputs", is_not ? 1 : 2);
                 if (is_not && inputs != 1) p.fail("inputs", "'not' takes one input");
                 if (!is_not && (inputs < 2 || inputs > 1000))
                   p.fail("inputs", "'inputs' must be between 2 and 1000 for '" + text + "'");
                 return std::make_unique<Logic>(op, inputs);
               });
}

}  // namespace rigflow
