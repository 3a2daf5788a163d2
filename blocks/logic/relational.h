// relational: compares two inputs, or an input against a constant, element by element.
//   inputs: in0, in1 (one inherited width n) — or, when `threshold` is given, in alone (width n:
//   the length of a vector threshold, else inherited)
//   outputs: out (n), 1 where the comparison holds, else 0 (dimensionless)
//   parameters: operator: < | <= | > | >= | == | !=, threshold (optional; number or vector, in
//   the unit of the input)
//   equation: out[i] = (in0[i] OP in1[i]) ? 1 : 0, or (in[i] OP threshold[i]) ? 1 : 0
//   modes (one per element, blocks/math/crossing_side.h): the side of zero of the difference
//   d = in0 - in1 (or in - threshold), frozen while integrating. The output is read off the side:
//   "<" is side < 0, "<=" side <= 0, and so on; "==" holds only while d is exactly 0 (equal
//   inputs from the start or after a jump), not at the instant a continuous d passes through 0.
//   zero crossings (one per element): d[i] (never exactly 0, see crossing_side.h); the flips are
//   located exactly.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Relational : public Block {
 public:
  enum class Operator { kLess, kLessEqual, kGreater, kGreaterEqual, kEqual, kNotEqual };
  // Two inputs; or, with a non-empty `threshold` (a scalar, or one per element), one.
  Relational(Operator op, const Eigen::VectorXd& threshold);
  std::string type_name() const override { return "relational"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

  // The operator named by `text` ("<", ">=", ...); false if there is none.
  static bool parse_operator(const std::string& text, Operator& op);

 private:
  void set_width(int width);
  double difference(const Context& context, int i) const {
    return context.input(0)[i] - (has_threshold_ ? threshold_[i] : context.input(1)[i]);
  }
  Operator op_;
  bool has_threshold_;
  Eigen::VectorXd threshold_;  // as given, then one per element once the width is known
};

void register_relational(BlockRegistry& registry);

}  // namespace rigflow
