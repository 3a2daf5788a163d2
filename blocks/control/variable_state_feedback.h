// variable_state_feedback: the state feedback u = u0 - K (x - x0) with the gain K arriving as a
// signal, row-major (K[i][j] at element i n + j), e.g. from a lookup_table that interpolates
// gains designed at several operating points (a gain schedule).
//   inputs:  K (m n), x (n)
//   output:  u (m); m is width(K) / width(x), unless u0 gives it
//   parameters: x0 (n), u0 (m): the operating point (zeros unless given)
#pragma once

#include "framework/registry.h"

namespace rigflow {

class VariableStateFeedback : public Block {
 public:
  VariableStateFeedback(const Eigen::VectorXd& x0, const Eigen::VectorXd& u0);
  std::string type_name() const override { return "variable_state_feedback"; }
  void calc_outputs(const Context& context) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

 private:
  bool has_x0_, has_u0_;
  int x0_ = -1, u0_ = -1;  // parameter indices (tunable set-points); not read when not given
};

void register_variable_state_feedback(BlockRegistry& registry);

}  // namespace rigflow
