#include "framework/values.h"

#include <muParser.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "framework/units.h"

namespace rigflow {

SourceLocation location_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

const YAML::Node* Scope::node(const std::string& name, std::string* file) const {
  auto it = nodes_.find(name);
  if (it == nodes_.end()) return nullptr;
  if (file) *file = it->second.second;
  return &it->second.first;
}

namespace {

double evaluate_expression(const std::string& text, const Scope& scope, const SourceLocation& where) {
  mu::Parser parser;
  try {
    parser.DefineConst("pi", M_PI);
    parser.DefineConst("e", M_E);
    for (const auto& [name, value] : scope.scalars()) parser.DefineConst(name, value);
    parser.SetExpr(text);
    return parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    // An unknown identifier is nearly always a misspelt parameter: name it and suggest one.
    const std::string token = e.GetToken();
    if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN && !token.empty() &&
        (std::isalpha(static_cast<unsigned char>(token[0])) || token[0] == '_')) {
      std::vector<std::string> names = {"pi", "e"};
      for (const auto& [name, value] : scope.scalars()) names.push_back(name);
      throw UserError(where, "cannot evaluate '" + text + "': unknown name '" + token + "'" +
                                 did_you_mean(token, names));
    }
    throw UserError(where, "cannot evaluate '" + text + "': " + e.GetMsg());
  }
}

std::string trim(const std::string& s) {
  size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  size_t end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

// YAML's and C's words for NaN and infinity (".nan", "-.inf", "inf", ...) and numbers too
// large for a double (1e999), which are never a parameter.
bool non_finite_literal(std::string text) {
  char* end = nullptr;
  const double number = std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0' && !std::isfinite(number)) return true;
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) text.erase(0, 1);
  if (!text.empty() && text[0] == '.') text.erase(0, 1);
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text == "nan" || text == "inf" || text == "infinity";
}

}  // namespace

double evaluate_scalar(const std::string& raw, const Scope& scope, const SourceLocation& where) {
  std::string text = trim(raw);
  if (text.empty()) throw UserError(where, "expected a number, got an empty value");
  const std::string not_finite = "'" + text + "' is not a finite number";
  if (non_finite_literal(text) || non_finite_literal(text.substr(0, text.find_last_of(" \t"))))
    throw UserError(where, not_finite);
  double value;
  // "<expression> <unit>": the unit is the last word, when it is one we know.
  size_t space = text.find_last_of(" \t");
  std::optional<double> scale;
  if (space != std::string::npos) scale = unit_scale(text.substr(space + 1));
  if (scale) {
    value = evaluate_expression(text.substr(0, space), scope, where) * *scale;
  } else {
    try {
      value = evaluate_expression(text, scope, where);
    } catch (const UserError&) {
      if (space != std::string::npos)
        throw UserError(where, "cannot read '" + text + "': '" + text.substr(space + 1) +
                                   "' is not a known unit or expression");
      throw;
    }
  }
  if (!std::isfinite(value))
    throw UserError(where, not_finite);
  return value;
}

double read_scalar(const YAML::Node& node, const Scope& scope, const std::string& file) {
  const SourceLocation where = location_of(node, file);
  if (!node.IsScalar()) throw UserError(where, "expected a number");
  return evaluate_scalar(node.Scalar(), scope, where);
}

Eigen::VectorXd read_vector(const YAML::Node& node, const Scope& scope, const std::string& file) {
  if (node.IsScalar()) {
    std::string named_file;
    if (const YAML::Node* named = scope.node(node.Scalar(), &named_file))
      return read_vector(*named, scope, named_file);
    return Eigen::VectorXd::Constant(1, read_scalar(node, scope, file));
  }
  if (!node.IsSequence()) throw UserError(location_of(node, file), "expected a number or a list of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  for (size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar())
      throw UserError(location_of(node[i], file), "expected a number in this list");
    v[static_cast<Eigen::Index>(i)] = read_scalar(node[i], scope, file);
  }
  return v;
}

Eigen::MatrixXd read_matrix(const YAML::Node& node, const Scope& scope, const std::string& file) {
  if (node.IsScalar()) {
    std::string named_file;
    if (const YAML::Node* named = scope.node(node.Scalar(), &named_file))
      return read_matrix(*named, scope, named_file);
    return Eigen::MatrixXd::Constant(1, 1, read_scalar(node, scope, file));
  }
  if (!node.IsSequence()) throw UserError(location_of(node, file), "expected a matrix (a list of rows)");
  if (node.size() == 0) return Eigen::MatrixXd(0, 0);
  bool rows_given = node[0].IsSequence();
  if (!rows_given) return read_vector(node, scope, file).transpose();
  const Eigen::Index rows = static_cast<Eigen::Index>(node.size());
  const Eigen::Index cols = static_cast<Eigen::Index>(node[0].size());
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const YAML::Node row = node[static_cast<size_t>(r)];
    if (!row.IsSequence())
      throw UserError(location_of(row, file), "expected a row (a list of numbers)");
    if (static_cast<Eigen::Index>(row.size()) != cols)
      throw UserError(location_of(row, file), "row " + std::to_string(r) + " has " +
                                                  std::to_string(row.size()) + " entries, row 0 has " +
                                                  std::to_string(cols));
    m.row(r) = read_vector(row, scope, file).transpose();
  }
  return m;
}

}  // namespace rigflow
