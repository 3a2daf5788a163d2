// The guards and expressions of a switch_supervisor (blocks/control/switch_supervisor.h).
//   GuardProgram reads the text: variables in slot order, muParser expressions, and conditions,
//   a tree of `and`/`or` over comparisons `a < b`, `a <= b`, `a > b`, `a >= b` (`and` binds
//   tighter than `or`; && and || too; parentheses group). It uses no muParser itself.
//   GuardEvaluator is the per-run half: a buffer of variable values and one muParser per
//   expression bound to it. Evaluating allocates nothing; each workspace has its own evaluator,
//   so one compiled diagram can run on several threads.
// A condition's value z is positive where it holds:  a < b, a <= b -> z = b - a - margin;
//   a > b, a >= b -> z = a - b - margin;  P and Q -> min(zP, zQ);  P or Q -> max(zP, zQ).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace mu {
class Parser;
}

namespace rigflow {

struct GuardCondition {
  enum Kind { kAnd, kOr, kLess, kLessEqual, kGreater, kGreaterEqual } kind;
  std::vector<int> children;  // kAnd, kOr: condition indices
  int left = -1, right = -1;  // comparisons: expression indices
  double margin = 0.0;
};

class GuardProgram {
 public:
  // A new variable in the next slot. Throws std::invalid_argument if the name is taken.
  int add_variable(const std::string& name);
  // A muParser expression; `owner` names it in errors ("expression 'e'", "guard 'x < 1'").
  int add_expression(const std::string& text, const std::string& owner);
  // Parses a condition. Throws std::invalid_argument for text that is not a condition.
  int add_condition(const std::string& text, double margin, const std::string& owner);

  const std::vector<std::string>& variables() const { return variables_; }
  const std::vector<GuardCondition>& conditions() const { return conditions_; }
  struct ExpressionText {
    std::string text, owner;
  };
  const std::vector<ExpressionText>& expressions() const { return expressions_; }
  // Expression `index` as written, without the blanks around it (a comparison's side).
  std::string expression_text(int index) const;

 private:
  std::vector<std::string> variables_;
  std::vector<ExpressionText> expressions_;
  std::vector<GuardCondition> conditions_;
};

class GuardEvaluator {
 public:
  // Compiles every expression of `program` (kept by reference: it must outlive this). Throws
  // std::invalid_argument "OWNER: cannot read 'TEXT': REASON" for an expression muParser rejects.
  explicit GuardEvaluator(const GuardProgram& program);
  ~GuardEvaluator();
  GuardEvaluator(const GuardEvaluator&) = delete;
  GuardEvaluator& operator=(const GuardEvaluator&) = delete;

  // The variables, by slot (GuardProgram::add_variable's return value).
  double* values() { return values_.data(); }
  double expression(int index) const;
  double condition_value(int index) const;
  // With the comparisons' own strictness (z > 0 for < and >, z >= 0 for <= and >=).
  bool condition_holds(int index) const;

 private:
  const GuardProgram& program_;
  std::vector<double> values_;  // sized once: the parsers hold pointers into it
  std::vector<std::unique_ptr<mu::Parser>> parsers_;
};

}  // namespace rigflow
