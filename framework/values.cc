#include "framework/values.h"

#include <muParser.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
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

// Whether the text before `i` ends with a number or a closing parenthesis, so that a unit may
// follow it without a space ("-20deg", "1e-3s", "(a+b)m"), and not with a name ("x1s").
bool number_or_group_before(const std::string& text, size_t i) {
  const auto numeric = [&](size_t k) { return std::isdigit(static_cast<unsigned char>(text[k])) || text[k] == '.'; };
  if (i == 0) return false;
  if (text[i - 1] == ')') return true;
  if (!numeric(i - 1)) return false;
  size_t word = i;  // the start of the letters, digits, '_' and '.' before i: a number or a name
  while (word > 0 && (std::isalnum(static_cast<unsigned char>(text[word - 1])) || text[word - 1] == '_' ||
                      text[word - 1] == '.'))
    --word;
  return numeric(word);
}

bool ends_with_operator(const std::string& text) {
  return !text.empty() && std::string("+-*/^(,<>=&|?:").find(text.back()) != std::string::npos;
}

struct SplitValue {
  std::string expression;
  std::optional<Unit> unit;
  std::string trailing_word;  // a word after the expression that is not a unit (for messages)
};

// "<expression> <unit>" or "<number><unit>": the unit is the longest run of last words that
// reads as one ("0.01 kg m²", "5 N m", "9.8 m/s^2"), when the words before it do not end with an
// operator ("2 * g" is an expression).
SplitValue split_unit(const std::string& text) {
  SplitValue split{text, std::nullopt, ""};
  const size_t last_space = text.find_last_of(" \t");
  if (last_space != std::string::npos) {
    for (size_t space = text.find_first_of(" \t"); space != std::string::npos;
         space = text.find_first_of(" \t", space + 1)) {
      const std::string head = trim(text.substr(0, space));
      if (head.empty() || ends_with_operator(head)) continue;
      std::optional<Unit> unit = parse_unit(text.substr(space + 1));
      if (unit) return {head, unit, ""};
    }
    split.trailing_word = text.substr(last_space + 1);
  }
  const size_t from = last_space == std::string::npos ? 1 : last_space + 2;
  for (size_t i = from; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    // A byte above ASCII starts a UTF-8 symbol ("5µs", "10Ω", "90°").
    if (!(std::isalpha(c) || c == '%' || c >= 0x80) || !number_or_group_before(text, i)) continue;
    if (std::optional<Unit> unit = parse_unit(text.substr(i))) return {text.substr(0, i), unit, ""};
    if (split.trailing_word.empty()) split.trailing_word = text.substr(i);
  }
  return split;
}

ValueDimension dimension_of_split(const SplitValue& split, const Scope& scope, const SourceLocation& where) {
  const ValueDimension of_expression = expression_dimension(
      split.expression, [&](const std::string& name) { return scope.dimension(name); },
      [&](const std::string& part) { return evaluate_expression(part, scope, where); }, where);
  if (!split.unit) return of_expression;
  return {of_expression.dimension * split.unit->dimension, true};
}

}  // namespace

Quantity evaluate_quantity(const std::string& raw, const Scope& scope, const SourceLocation& where) {
  std::string text = trim(raw);
  if (text.empty()) throw UserError(where, "expected a number, got an empty value");
  const std::string not_finite = "'" + text + "' is not a finite number";
  if (non_finite_literal(text) || non_finite_literal(text.substr(0, text.find_last_of(" \t"))))
    throw UserError(where, not_finite);
  const SplitValue split = split_unit(text);
  if (split.unit && non_finite_literal(split.expression)) throw UserError(where, not_finite);
  Quantity quantity;
  if (split.unit) {
    quantity.value = evaluate_expression(split.expression, scope, where) * split.unit->scale;
  } else {
    try {
      quantity.value = evaluate_expression(text, scope, where);
    } catch (const UserError&) {
      if (!split.trailing_word.empty())
        throw UserError(where, "cannot read '" + text + "': '" + split.trailing_word +
                                   "' is not a known unit or expression");
      throw;
    }
  }
  if (!std::isfinite(quantity.value)) throw UserError(where, not_finite);
  quantity.dimension = dimension_of_split(split, scope, where);
  return quantity;
}

ValueDimension value_dimension(const std::string& text, const Scope& scope, const SourceLocation& where) {
  return dimension_of_split(split_unit(trim(text)), scope, where);
}

double evaluate_scalar(const std::string& text, const Scope& scope, const SourceLocation& where) {
  return evaluate_quantity(text, scope, where).value;
}

void check_dimension(const Quantity& quantity, const Expected& expected, const std::string& text,
                     const SourceLocation& where) {
  if (!expected.dimension || !quantity.dimension.known) return;
  if (dimension_accepts(*expected.dimension, quantity.dimension.dimension)) return;
  // "3 g" for an acceleration: g is the gram in SI; say which symbol the user meant.
  const bool gravity_meant = *expected.dimension == dimension::kAcceleration &&
                             quantity.dimension.dimension == dimension::kMass;
  throw UserError(where, expected.context + "'" + expected.key + "' is " + dimension_name(*expected.dimension) +
                             ", but '" + trim(text) + "' is " + dimension_name(quantity.dimension.dimension) +
                             (gravity_meant ? " (g is the gram; the standard gravity is g_n, 9.80665 m/s^2)" : ""));
}

Quantity read_quantity(const YAML::Node& node, const Scope& scope, const std::string& file) {
  const SourceLocation where = location_of(node, file);
  if (!node.IsScalar()) throw UserError(where, "expected a number");
  return evaluate_quantity(node.Scalar(), scope, where);
}

double read_scalar(const YAML::Node& node, const Scope& scope, const std::string& file) {
  return read_quantity(node, scope, file).value;
}

double read_scalar(const YAML::Node& node, const Scope& scope, const std::string& file, const Expected& expected) {
  const Quantity quantity = read_quantity(node, scope, file);
  check_dimension(quantity, expected, node.Scalar(), location_of(node, file));
  return quantity.value;
}

Eigen::VectorXd read_vector(const YAML::Node& node, const Scope& scope, const std::string& file,
                            const Expected& expected) {
  if (node.IsScalar()) {
    std::string named_file;
    if (const YAML::Node* named = scope.node(node.Scalar(), &named_file))
      return read_vector(*named, scope, named_file, expected);
    return Eigen::VectorXd::Constant(1, read_scalar(node, scope, file, expected));
  }
  if (!node.IsSequence()) throw UserError(location_of(node, file), "expected a number or a list of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  for (size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar())
      throw UserError(location_of(node[i], file), "expected a number in this list");
    v[static_cast<Eigen::Index>(i)] = read_scalar(node[i], scope, file, expected);
  }
  return v;
}

Eigen::MatrixXd read_matrix(const YAML::Node& node, const Scope& scope, const std::string& file,
                            const Expected& expected) {
  if (node.IsScalar()) {
    std::string named_file;
    if (const YAML::Node* named = scope.node(node.Scalar(), &named_file))
      return read_matrix(*named, scope, named_file, expected);
    return Eigen::MatrixXd::Constant(1, 1, read_scalar(node, scope, file, expected));
  }
  if (!node.IsSequence()) throw UserError(location_of(node, file), "expected a matrix (a list of rows)");
  if (node.size() == 0) return Eigen::MatrixXd(0, 0);
  bool rows_given = node[0].IsSequence();
  if (!rows_given) return read_vector(node, scope, file, expected).transpose();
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
    m.row(r) = read_vector(row, scope, file, expected).transpose();
  }
  return m;
}

std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

}  // namespace rigflow
