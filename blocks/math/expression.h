// expression: a formula over named scalar inputs and the diagram's scalar parameters,
// evaluated by muParser.
//   inputs: one scalar port per name in `inputs` (e.g. inputs: [x, v] gives ports x and v)
//   outputs: out (1), directly fed through by exactly the inputs the formula uses
//   parameters: inputs (list of names, default none), formula (muParser syntax, e.g.
//               "-k*x - c*v"; names are the inputs, the diagram's scalar parameters, pi and e)
//   equation: out = formula(inputs, parameters)
// The formula is parsed and compiled to muParser bytecode once, in the constructor; evaluating
// it then allocates nothing. muParser reads the inputs from variables bound to this block's own
// mutable scratch, which calc_outputs fills before evaluating. So, unlike other blocks, this one
// is not safe to evaluate from two threads at once: a CompiledDiagram holding an expression block
// must not be shared between threads (give each thread its own compiled diagram).
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/registry.h"

namespace mu {
class Parser;
}

namespace rigflow {

// A problem in the formula text itself (as opposed to the input names).
class FormulaError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Expression : public Block {
 public:
  // `constants`: named values the formula may use (the diagram's scalar parameters).
  Expression(const std::vector<std::string>& input_names, const std::string& formula,
             const std::map<std::string, double>& constants);
  ~Expression() override;
  std::string type_name() const override { return "expression"; }
  void calc_outputs(const Context& context) const override;
  const std::string& formula() const { return formula_; }

 private:
  std::string formula_;
  std::unique_ptr<mu::Parser> parser_;
  // muParser's variables point into this array; written by calc_outputs (hence not thread safe).
  std::unique_ptr<double[]> input_values_;
  int num_inputs_;
};

void register_expression(BlockRegistry& registry);

}  // namespace rigflow
