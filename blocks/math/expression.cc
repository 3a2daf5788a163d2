#include "blocks/math/expression.h"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "framework/error.h"

namespace rigflow {

namespace {

bool is_identifier(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::string joined(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace

Expression::Expression(const std::vector<std::string>& input_names, const std::string& formula,
                       const std::map<std::string, double>& constants)
    : formula_(formula), input_names_(input_names), constants_(constants),
      num_inputs_(static_cast<int>(input_names.size())) {
  for (const auto& name : input_names) {
    if (!is_identifier(name))
      throw std::invalid_argument("input name '" + name + "' is not a valid name (letters, digits, _)");
    if (constants.count(name))
      throw std::invalid_argument("input '" + name + "' has the name of a diagram parameter; rename one of them");
    declare_input(name, 1);  // throws std::logic_error on a repeated name: check first
  }
  // Newlines from a YAML block scalar are spaces to muParser; the length stays the same, so
  // muParser's positions still point into the text as written.
  std::string text = formula;
  std::replace_if(text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r' || c == '\t'; }, ' ');
  if (text.find_first_not_of(' ') == std::string::npos) throw FormulaError("'formula' is empty");
  text_ = text;

  std::vector<std::string> known_names;
  for (const auto& [name, value] : constants) known_names.push_back(name);
  for (const auto& name : input_names) known_names.push_back(name);
  std::vector<int> used_inputs;
  std::vector<double> trial_values(std::max<size_t>(1, input_names.size()), 0.0);
  try {
    const std::unique_ptr<mu::Parser> parser = unevaluated_parser(trial_values.data());
    // GetUsedVar parses without compiling for evaluation (the feedthrough needs it), then Eval
    // proves the formula compiles.
    const mu::varmap_type& used = parser->GetUsedVar();
    for (int i = 0; i < num_inputs_; ++i)
      if (used.count(input_names[i])) used_inputs.push_back(i);
    parser->Eval();
  } catch (const mu::Parser::exception_type& error) {
    const std::string where = " at character " + std::to_string(error.GetPos() + 1) + " of '" + formula + "'";
    if (error.GetCode() == mu::ecUNASSIGNABLE_TOKEN) {
      const std::string token = error.GetToken();
      throw FormulaError("unknown name '" + token + "'" + where + did_you_mean(token, known_names) +
                         "; inputs: " + joined(input_names) + "; parameters: " +
                         joined(std::vector<std::string>(known_names.begin(), known_names.end() - num_inputs_)));
    }
    if (error.GetCode() == mu::ecINVALID_NAME || error.GetCode() == mu::ecNAME_CONFLICT)
      throw std::invalid_argument("cannot use '" + error.GetToken() + "' as a name: " + error.GetMsg());
    const std::string position = error.GetPos() >= 0 ? " (at character " + std::to_string(error.GetPos() + 1) + ")" : "";
    throw FormulaError("cannot parse formula '" + formula + "': " + error.GetMsg() + position);
  }
  declare_output("out", 1, used_inputs);
}

Expression::~Expression() = default;

class Expression::Scratch : public BlockScratch {
 public:
  std::vector<double> inputs;  // sized once: the parser holds pointers into it
  std::unique_ptr<mu::Parser> parser;
};

std::unique_ptr<mu::Parser> Expression::unevaluated_parser(double* values) const {
  auto parser = std::make_unique<mu::Parser>();
  parser->DefineConst("pi", M_PI);
  parser->DefineConst("e", M_E);
  for (const auto& [name, value] : constants_) parser->DefineConst(name, value);
  for (int i = 0; i < num_inputs_; ++i) parser->DefineVar(input_names_[i], &values[i]);
  parser->SetExpr(text_);
  return parser;
}

std::unique_ptr<BlockScratch> Expression::make_scratch(const std::vector<Eigen::VectorXd>&) const {
  auto scratch = std::make_unique<Scratch>();
  scratch->inputs.assign(std::max(1, num_inputs_), 0.0);
  scratch->parser = unevaluated_parser(scratch->inputs.data());
  scratch->parser->Eval();  // compiles the bytecode now, so calc_outputs never parses (nor allocates)
  return scratch;
}

void Expression::calc_outputs(const Context& context) const {
  Scratch& scratch = context.scratch<Scratch>();
  for (int i = 0; i < num_inputs_; ++i) scratch.inputs[i] = context.input(i)[0];
  context.output(0)[0] = scratch.parser->Eval();
}

void register_expression(BlockRegistry& registry) {
  registry.add({"expression", "math", "A muParser formula over named scalar inputs and the diagram's parameters.",
                {{"one per name in inputs", "1", "the formula's variables"}},
                {{"out", "1", "the formula's value"}},
                {{"inputs", "list of names", "[]", "names of the scalar inputs, e.g. [x, v]", "none"},
                 {"formula", "string", "", "muParser formula, e.g. \"-k*x - c*v\"", "none"}},
                "out = formula(inputs, parameters)"},
               [](const BlockParameters& p) -> std::unique_ptr<Block> {
                 std::vector<std::string> names;
                 if (p.has("inputs")) {
                   const YAML::Node node = p.raw("inputs");
                   if (node.IsScalar()) {
                     names.push_back(node.Scalar());
                   } else if (node.IsSequence()) {
                     for (const auto& item : node) {
                       if (!item.IsScalar()) p.fail("inputs", "'inputs' must be a list of names");
                       names.push_back(item.Scalar());
                     }
                   } else {
                     p.fail("inputs", "'inputs' must be a list of names");
                   }
                   for (size_t i = 0; i < names.size(); ++i)
                     for (size_t j = 0; j < i; ++j)
                       if (names[i] == names[j]) p.fail("inputs", "input name '" + names[i] + "' is given twice");
                 }
                 const std::string formula = p.text("formula");
                 try {
                   return std::make_unique<Expression>(names, formula, p.scope().scalars());
                 } catch (const FormulaError& error) {
                   p.fail("formula", error.what());
                 } catch (const std::invalid_argument& error) {
                   p.fail("inputs", error.what());
                 }
               });
}

}  // namespace rigflow
