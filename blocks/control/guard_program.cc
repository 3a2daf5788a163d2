#include "blocks/control/guard_program.h"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <tuple>

namespace rigflow {
namespace {

bool identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::string trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\n");
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(" \t\n") - begin + 1);
}

// Positions of a boolean operator (`word` or `symbol`) at parenthesis depth 0.
std::vector<std::pair<size_t, size_t>> split_points(const std::string& text, const std::string& word,
                                                    const std::string& symbol) {
  std::vector<std::pair<size_t, size_t>> points;  // position, length
  int depth = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (depth != 0) continue;
    if (text.compare(i, symbol.size(), symbol) == 0) {
      points.emplace_back(i, symbol.size());
      i += symbol.size() - 1;
    } else if (text.compare(i, word.size(), word) == 0 && (i == 0 || !identifier_char(text[i - 1])) &&
               (i + word.size() >= text.size() || !identifier_char(text[i + word.size()]))) {
      points.emplace_back(i, word.size());
      i += word.size() - 1;
    }
  }
  return points;
}

std::vector<std::string> split(const std::string& text, const std::vector<std::pair<size_t, size_t>>& points) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (const auto& [position, length] : points) {
    parts.push_back(text.substr(start, position - start));
    start = position + length;
  }
  parts.push_back(text.substr(start));
  return parts;
}

// True if `text` is "( ... )" with the first parenthesis closing at the very end.
bool wrapped_in_parentheses(const std::string& text) {
  if (text.size() < 2 || text.front() != '(' || text.back() != ')') return false;
  int depth = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '(') ++depth;
    if (text[i] == ')' && --depth == 0) return i == text.size() - 1;
  }
  return false;
}

}  // namespace

int GuardProgram::add_variable(const std::string& name) {
  if (std::find(variables_.begin(), variables_.end(), name) != variables_.end())
    throw std::invalid_argument("the name '" + name + "' is defined twice");
  variables_.push_back(name);
  return static_cast<int>(variables_.size()) - 1;
}

int GuardProgram::add_expression(const std::string& text, const std::string& owner) {
  expressions_.push_back({text, owner});
  return static_cast<int>(expressions_.size()) - 1;
}

std::string GuardProgram::expression_text(int index) const { return trim(expressions_[index].text); }

int GuardProgram::add_condition(const std::string& raw, double margin, const std::string& owner) {
  const std::string text = trim(raw);
  if (text.empty()) throw std::invalid_argument("an empty condition");
  for (const auto& [word, symbol, kind] : {std::make_tuple("or", "||", GuardCondition::kOr),
                                           std::make_tuple("and", "&&", GuardCondition::kAnd)}) {
    const auto points = split_points(text, word, symbol);
    if (points.empty()) continue;
    GuardCondition node{kind, {}, -1, -1, 0.0};
    for (const auto& part : split(text, points)) node.children.push_back(add_condition(part, margin, owner));
    conditions_.push_back(node);
    return static_cast<int>(conditions_.size()) - 1;
  }
  // A comparison at depth 0, else a parenthesised condition.
  int depth = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (depth != 0 || (c != '<' && c != '>')) continue;
    const bool or_equal = i + 1 < text.size() && text[i + 1] == '=';
    GuardCondition node{c == '<' ? (or_equal ? GuardCondition::kLessEqual : GuardCondition::kLess)
                                 : (or_equal ? GuardCondition::kGreaterEqual : GuardCondition::kGreater),
                        {}, -1, -1, margin};
    const std::string right = text.substr(i + (or_equal ? 2 : 1));
    if (right.find_first_of("<>") != std::string::npos)
      throw std::invalid_argument("chained comparisons are not supported; combine them with 'and'");
    node.left = add_expression(text.substr(0, i), owner);
    node.right = add_expression(right, owner);
    conditions_.push_back(node);
    return static_cast<int>(conditions_.size()) - 1;
  }
  if (wrapped_in_parentheses(text)) return add_condition(text.substr(1, text.size() - 2), margin, owner);
  throw std::invalid_argument("'" + text + "' is not a comparison (use <, <=, > or >=)");
}

GuardEvaluator::GuardEvaluator(const GuardProgram& program)
    : program_(program), values_(program.variables().size(), 0.0) {
  for (const auto& expression : program.expressions()) {
    auto parser = std::make_unique<mu::Parser>();
    try {
      for (size_t slot = 0; slot < values_.size(); ++slot) parser->DefineVar(program.variables()[slot], &values_[slot]);
      parser->SetExpr(expression.text);
      parser->Eval();  // parses now (errors here, not while simulating) and builds the bytecode
    } catch (const mu::Parser::exception_type& e) {
      throw std::invalid_argument(expression.owner + ": cannot read '" + expression.text + "': " + e.GetMsg());
    }
    parsers_.push_back(std::move(parser));
  }
}

GuardEvaluator::~GuardEvaluator() = default;

double GuardEvaluator::expression(int index) const { return parsers_[index]->Eval(); }

double GuardEvaluator::condition_value(int index) const {
  const GuardCondition& c = program_.conditions()[index];
  switch (c.kind) {
    case GuardCondition::kAnd:
    case GuardCondition::kOr: {
      double value = condition_value(c.children[0]);
      for (size_t i = 1; i < c.children.size(); ++i) {
        const double v = condition_value(c.children[i]);
        value = c.kind == GuardCondition::kAnd ? std::min(value, v) : std::max(value, v);
      }
      return value;
    }
    case GuardCondition::kLess:
    case GuardCondition::kLessEqual:
      return expression(c.right) - expression(c.left) - c.margin;
    default:
      return expression(c.left) - expression(c.right) - c.margin;
  }
}

bool GuardEvaluator::condition_holds(int index) const {
  const GuardCondition& c = program_.conditions()[index];
  if (c.kind == GuardCondition::kAnd || c.kind == GuardCondition::kOr) {
    for (int child : c.children) {
      const bool holds = condition_holds(child);
      if (c.kind == GuardCondition::kAnd && !holds) return false;
      if (c.kind == GuardCondition::kOr && holds) return true;
    }
    return c.kind == GuardCondition::kAnd;
  }
  const double value = condition_value(index);
  return c.kind == GuardCondition::kLess || c.kind == GuardCondition::kGreater ? value > 0 : value >= 0;
}

}  // namespace rigflow
