#include "framework/expression_dimension.h"

#include <cctype>
#include <set>
#include <vector>

namespace rigflow {

namespace {

struct Token {
  enum class Kind { kNumber, kName, kOperator, kOpen, kClose, kComma, kEnd } kind;
  std::string text;
  size_t begin = 0, end = 0;  // the token's place in the expression
};

// Not a syntax the checker knows, though muParser accepted the text: the checker gives up on it.
struct NotUnderstood {};

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> tokens;
  size_t i = 0;
  const auto is_digit = [&](size_t k) { return k < text.size() && std::isdigit(static_cast<unsigned char>(text[k])); };
  while (i < text.size()) {
    const char c = text[i];
    const size_t begin = i;
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (is_digit(i) || (c == '.' && is_digit(i + 1))) {
      while (is_digit(i) || (i < text.size() && text[i] == '.')) ++i;
      if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
        size_t k = i + 1;
        if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
        if (is_digit(k)) {
          i = k;
          while (is_digit(i)) ++i;
        }
      }
      tokens.push_back({Token::Kind::kNumber, text.substr(begin, i - begin), begin, i});
      continue;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) ++i;
      tokens.push_back({Token::Kind::kName, text.substr(begin, i - begin), begin, i});
      continue;
    }
    static const std::set<std::string> two_character = {"<=", ">=", "==", "!=", "&&", "||"};
    if (i + 1 < text.size() && two_character.count(text.substr(i, 2))) {
      tokens.push_back({Token::Kind::kOperator, text.substr(i, 2), i, i + 2});
      i += 2;
      continue;
    }
    ++i;
    if (std::string("+-*/^<>?:").find(c) != std::string::npos) {
      tokens.push_back({Token::Kind::kOperator, std::string(1, c), begin, i});
    } else if (c == '(' || c == ')' || c == ',') {
      const auto kind = c == '(' ? Token::Kind::kOpen : c == ')' ? Token::Kind::kClose : Token::Kind::kComma;
      tokens.push_back({kind, std::string(1, c), begin, i});
    } else {
      tokens.push_back({Token::Kind::kOperator, std::string(1, c), begin, i});  // refused by the parser
    }
  }
  tokens.push_back({Token::Kind::kEnd, "", text.size(), text.size()});
  return tokens;
}

// Two dimensions that may be added, compared or chosen between: the same apart from a radian one
// of them leaves out (an angle plus a dimensionless offset). nullopt when they differ.
// The rules are dimension_accepts' (units.h): a frequency and an angular rate do not mix.
std::optional<ValueDimension> alike(const ValueDimension& a, const ValueDimension& b) {
  if (!a.known) return b;
  if (!b.known) return a;
  if (dimension_accepts(a.dimension, b.dimension)) return a;
  if (dimension_accepts(b.dimension, a.dimension)) return b;
  return std::nullopt;
}

class DimensionParser {
 public:
  DimensionParser(const std::string& text, const DimensionOfName& dimension_of, const EvaluateText& evaluate,
                  const SourceLocation& where)
      : text_(text), tokens_(tokenize(text)), dimension_of_(dimension_of), evaluate_(evaluate), where_(where) {}

  ValueDimension parse() {
    ValueDimension result = conditional();
    if (peek().kind != Token::Kind::kEnd) throw NotUnderstood{};
    return result;
  }

  // Whether any name in the text carries a unit (what decides a text the parser gives up on).
  bool mentions_a_unit() const {
    for (const Token& t : tokens_)
      if (t.kind == Token::Kind::kName && dimension_of_(t.text)) return true;
    return false;
  }

 private:
  const Token& peek() const { return tokens_[position_]; }
  bool accept(const std::string& op) {
    if (peek().kind != Token::Kind::kOperator || peek().text != op) return false;
    ++position_;
    return true;
  }
  void expect(Token::Kind kind) {
    if (peek().kind != kind) throw NotUnderstood{};
    ++position_;
  }
  std::string span(size_t first_token) const {
    const size_t begin = tokens_[first_token].begin, end = tokens_[position_ - 1].end;
    return text_.substr(begin, end - begin);
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw UserError(where_, "cannot evaluate '" + text_ + "': " + message);
  }
  ValueDimension combine(const ValueDimension& a, const ValueDimension& b, const std::string& verb) const {
    if (auto both = alike(a, b)) return *both;
    fail("cannot " + verb + " " + dimension_name(a.dimension) + " and " + dimension_name(b.dimension));
  }

  ValueDimension conditional() {
    ValueDimension condition = logical();
    if (!accept("?")) return condition;
    ValueDimension yes = conditional();
    if (!accept(":")) throw NotUnderstood{};
    ValueDimension no = conditional();
    return combine(yes, no, "choose between");
  }

  ValueDimension logical() {
    ValueDimension left = comparison();
    while (accept("&&") || accept("||")) {
      comparison();
      left = {};  // a truth value: a bare number
    }
    return left;
  }

  ValueDimension comparison() {
    ValueDimension left = sum();
    for (const char* op : {"<", ">", "<=", ">=", "==", "!="}) {
      if (!accept(op)) continue;
      combine(left, comparison(), "compare");
      return {};
    }
    return left;
  }

  ValueDimension sum() {
    ValueDimension left = product();
    while (true) {
      if (accept("+")) {
        left = combine(left, product(), "add");
      } else if (accept("-")) {
        left = combine(left, product(), "subtract");
      } else {
        return left;
      }
    }
  }

  ValueDimension product() {
    ValueDimension left = unary();
    while (true) {
      const bool multiply = accept("*");
      if (!multiply && !accept("/")) return left;
      const ValueDimension right = unary();
      left = {multiply ? left.dimension * right.dimension : left.dimension / right.dimension, left.known || right.known};
    }
  }

  ValueDimension unary() {
    if (accept("-") || accept("+")) return unary();
    return power();
  }

  ValueDimension power() {
    const size_t base_begin = position_;
    ValueDimension base = primary();
    const std::string base_text = span(base_begin);
    if (!accept("^")) return base;
    const size_t exponent_begin = position_;
    const ValueDimension exponent = unary();
    const std::string exponent_text = span(exponent_begin);
    if (exponent.known && !exponent.dimension.is_dimensionless())
      fail("the exponent '" + exponent_text + "' is " + dimension_name(exponent.dimension) + ", not a number");
    if (!base.known) return base;
    const double p = evaluate_(exponent_text);
    const std::optional<Dimension> raised = base.dimension.raised_to(p);
    if (!raised)
      fail("'" + base_text + "' is " + dimension_name(base.dimension) + ", which has no power " + exponent_text);
    return {*raised, true};
  }

  ValueDimension primary() {
    const Token token = peek();
    if (token.kind == Token::Kind::kNumber) {
      ++position_;
      return {};
    }
    if (token.kind == Token::Kind::kOpen) {
      ++position_;
      ValueDimension inside = conditional();
      expect(Token::Kind::kClose);
      return inside;
    }
    if (token.kind != Token::Kind::kName) throw NotUnderstood{};
    ++position_;
    if (peek().kind == Token::Kind::kOpen) return call(token.text);
    if (const std::optional<Dimension> d = dimension_of_(token.text)) return {*d, true};
    return {};
  }

  ValueDimension call(const std::string& function) {
    expect(Token::Kind::kOpen);
    std::vector<ValueDimension> arguments;
    std::vector<std::string> texts;
    if (peek().kind != Token::Kind::kClose) {
      do {
        const size_t begin = position_;
        arguments.push_back(conditional());
        texts.push_back(span(begin));
      } while (peek().kind == Token::Kind::kComma && (++position_, true));
    }
    expect(Token::Kind::kClose);
    return apply(function, arguments, texts);
  }

  ValueDimension apply(const std::string& f, const std::vector<ValueDimension>& args,
                       const std::vector<std::string>& texts) const {
    static const std::set<std::string> trigonometric = {"sin", "cos", "tan"};
    static const std::set<std::string> inverse_trigonometric = {"asin", "acos", "atan"};
    static const std::set<std::string> of_numbers = {"sinh", "cosh", "tanh", "asinh", "acosh", "atanh",
                                                     "exp",  "log",  "ln",   "log2",  "log10"};
    static const std::set<std::string> keeping = {"abs", "rint"};
    static const std::set<std::string> of_alike = {"min", "max", "sum", "avg", "atan2"};
    const auto refuse = [&](size_t i, const std::string& wanted) {
      fail(f + " takes " + wanted + ", but '" + texts[i] + "' is " + dimension_name(args[i].dimension));
    };
    const bool one = args.size() == 1;
    if (one && trigonometric.count(f)) {
      if (args[0].known && (!args[0].dimension.without_angle().is_dimensionless() || args[0].dimension.angle > 1))
        refuse(0, "an angle or a plain number");
      return {Dimension{}, args[0].known};
    }
    if (one && (inverse_trigonometric.count(f) || of_numbers.count(f))) {
      if (args[0].known && !args[0].dimension.is_dimensionless()) refuse(0, "a plain number");
      return {inverse_trigonometric.count(f) ? dimension::kAngle : Dimension{}, args[0].known};
    }
    if (one && f == "sqrt") {
      if (!args[0].known) return args[0];
      const std::optional<Dimension> root = args[0].dimension.raised_to(0.5);
      if (!root) refuse(0, "a quantity whose square root has a unit");
      return {*root, true};
    }
    if (one && keeping.count(f)) return args[0];
    if (one && f == "sign") return {Dimension{}, args[0].known};
    if (!args.empty() && of_alike.count(f)) {
      ValueDimension common = args[0];
      for (size_t i = 1; i < args.size(); ++i) {
        const std::optional<ValueDimension> next = alike(common, args[i]);
        if (!next) refuse(i, dimension_name(common.dimension) + " like its other arguments");
        common = *next;
      }
      if (f == "atan2") return {dimension::kAngle, common.known};
      return common;
    }
    // A function muParser knows and this list does not: fine on bare numbers only.
    for (size_t i = 0; i < args.size(); ++i)
      if (args[i].known) fail("the dimension of " + f + "(...) of " + dimension_name(args[i].dimension) + " is not known");
    return {};
  }

  const std::string& text_;
  std::vector<Token> tokens_;
  size_t position_ = 0;
  const DimensionOfName& dimension_of_;
  const EvaluateText& evaluate_;
  const SourceLocation& where_;
};

}  // namespace

ValueDimension expression_dimension(const std::string& text, const DimensionOfName& dimension_of,
                                    const EvaluateText& evaluate, const SourceLocation& where) {
  DimensionParser parser(text, dimension_of, evaluate, where);
  try {
    return parser.parse();
  } catch (const NotUnderstood&) {
    // A syntax muParser takes and the checker does not: harmless without units, refused with them.
    if (parser.mentions_a_unit())
      throw UserError(where, "cannot work out the dimension of '" + text + "'");
    return {};
  }
}

}  // namespace rigflow
