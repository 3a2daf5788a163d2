// expression: a formula over named scalar inputs and the diagram's scalar parameters,
// evaluated by muParser.
//   inputs: one scalar port per name in `inputs` (e.g. inputs: [x, v] gives ports x and v)
//   outputs: out (1), directly fed through by exactly the inputs the formula uses
//   parameters: inputs (list of names, default none), formula (muParser syntax, e.g.
//               "-k*x - c*v"; names are the inputs, the diagram's scalar parameters, pi and e)
//   equation: out = formula(inputs, parameters)
// The formula is checked in the constructor, and compiled to muParser bytecode once per
// workspace (make_scratch): muParser reads the inputs from variables bound to that workspace's
// scratch, which calc_outputs fills before evaluating. Evaluating allocates nothing, and one
// compiled diagram can run on several threads (each with its own workspace).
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
  std::unique_ptr<BlockScratch> make_scratch(const std::vector<Eigen::VectorXd>& parameters) const override;

 private:
  class Scratch;
  // A parser set to the formula, with the inputs bound to `values` (one per input); not yet
  // evaluated, so not yet compiled to bytecode.
  std::unique_ptr<mu::Parser> unevaluated_parser(double* values) const;

  std::string formula_;
  std::string text_;  // the formula with newlines and tabs as spaces
  std::vector<std::string> input_names_;
  std::map<std::string, double> constants_;
  int num_inputs_;
};

void register_expression(BlockRegistry& registry);

}  // namespace rigflow
