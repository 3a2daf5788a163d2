#include "blocks/logic/relational.h"

#include <stdexcept>

#include "blocks/math/crossing_side.h"

namespace rigflow {

bool Relational::parse_operator(const std::string& text, Operator& op) {
  static const std::pair<const char*, Operator> names[] = {
      {"<", Operator::kLess},          {"<=", Operator::kLessEqual}, {">", Operator::kGreater},
      {">=", Operator::kGreaterEqual}, {"==", Operator::kEqual},     {"!=", Operator::kNotEqual}};
  for (const auto& [name, value] : names)
    if (text == name) {
      op = value;
      return true;
    }
  return false;
}

Relational::Relational(Operator op, const Eigen::VectorXd& threshold)
    : op_(op), has_threshold_(threshold.size() > 0), threshold_(threshold) {
  if (has_threshold_) {
    const int width = threshold.size() > 1 ? static_cast<int>(threshold.size()) : kInheritedWidth;
    declare_input("in", width);
    declare_output("out", width, Feedthrough::kAll);
    if (width != kInheritedWidth) set_width(width);
  } else {
    declare_input("in0", kInheritedWidth);
    declare_input("in1", kInheritedWidth);
    declare_output("out", kInheritedWidth, Feedthrough::kAll);
  }
}

void Relational::set_width(int width) {
  if (has_threshold_ && threshold_.size() == 1) threshold_ = Eigen::VectorXd::Constant(width, threshold_[0]);
  declare_zero_crossings(width);
  declare_modes(width);
}

void Relational::resolve_widths(const std::vector<int>& input_widths) {
  if (input_widths.size() == 2 && input_widths[0] != input_widths[1])
    throw std::invalid_argument("inputs of a relational must have one width: in0 has " + std::to_string(input_widths[0]) +
                                ", in1 has " + std::to_string(input_widths[1]));
  Block::resolve_widths(input_widths);
  set_width(inputs()[0].width);
}

void Relational::calc_outputs(const Context& context) const {
  const int* mode = context.modes();
  double* out = context.output(0);
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) {
    const int side = mode[i];  // frozen: the output may only flip at an event
    bool holds = false;
    switch (op_) {
      case Operator::kLess: holds = side < 0; break;
      case Operator::kLessEqual: holds = side <= 0; break;
      case Operator::kGreater: holds = side > 0; break;
      case Operator::kGreaterEqual: holds = side >= 0; break;
      case Operator::kEqual: holds = side == 0; break;
      case Operator::kNotEqual: holds = side != 0; break;
    }
    out[i] = holds ? 1.0 : 0.0;
  }
}

void Relational::calc_zero_crossings(const Context& context) const {
  const int* mode = context.modes();
  double* z = context.zero_crossings();
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) z[i] = side_crossing(difference(context, i), mode[i]);
}

void Relational::update_modes(const Context& context) const {
  int* mode = context.modes();
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) mode[i] = side_of(difference(context, i), mode[i]);
}

void register_relational(BlockRegistry& registry) {
  registry.add({"relational", "logic",
                "Compares two inputs (or an input with a threshold) element by element: 1 where the comparison holds, else 0; flips located exactly.",
                {{"in0, in1", "inherited (equal)", "left and right operands (without threshold)"},
                 {"in", "length of a vector threshold, else inherited", "left operand (with threshold)"}},
                {{"out", "width of the inputs", "1 where the comparison holds, else 0", "1"}},
                {{"operator", "one of: <, <=, >, >=, ==, !=", "", "the comparison", "none"},
                 {"threshold", "number or vector", "(none: two inputs)",
                  "right operand as a constant; the block then has one input", "inherited"}},
                "out = (in0 OP in1) ? 1 : 0, or (in OP threshold) ? 1 : 0, per element; == holds only while the operands are exactly equal"},
               [](const BlockParameters& p) {
                 Relational::Operator op;
                 const std::string text = p.text("operator");
                 if (!Relational::parse_operator(text, op))
                   p.fail("operator", "'operator' must be one of <, <=, >, >=, ==, !=, got '" + text + "'");
                 const Eigen::VectorXd threshold = p.has("threshold") ? p.vector("threshold") : Eigen::VectorXd();
                 if (p.has("threshold") && threshold.size() == 0) p.fail("threshold", "'threshold' must not be empty");
                 return std::make_unique<Relational>(op, threshold);
               });
}

}  // namespace rigflow
