#include "blocks/control/variable_state_feedback.h"

#include <stdexcept>

namespace rigflow {

VariableStateFeedback::VariableStateFeedback(const Eigen::VectorXd& x0, const Eigen::VectorXd& u0)
    : has_x0_(x0.size() > 0), has_u0_(u0.size() > 0) {
  if (!x0.allFinite() || !u0.allFinite()) throw std::invalid_argument("'x0' and 'u0' must be finite");
  declare_input("K", has_x0_ && has_u0_ ? static_cast<int>(x0.size() * u0.size()) : kInheritedWidth);
  declare_input("x", has_x0_ ? static_cast<int>(x0.size()) : kInheritedWidth);
  declare_output("u", has_u0_ ? static_cast<int>(u0.size()) : kInheritedWidth, Feedthrough::kAll);
  x0_ = declare_parameter("x0", x0, /*tunable=*/has_x0_);
  u0_ = declare_parameter("u0", u0, /*tunable=*/has_u0_);
}

void VariableStateFeedback::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  const int gains = inputs()[0].width, n = inputs()[1].width;
  if (n < 1 || gains % n != 0)
    throw std::invalid_argument("input 'K' has width " + std::to_string(gains) + ", not a multiple of the width of 'x' (" +
                                std::to_string(n) + "): K is m x n, row-major");
  const int m = gains / n;
  if (has_u0_ && outputs()[0].width != m)
    throw std::invalid_argument("'u0' has " + std::to_string(outputs()[0].width) + " values but K (width " +
                                std::to_string(gains) + ") over x (width " + std::to_string(n) + ") makes " +
                                std::to_string(m) + " inputs");
  set_output_width(0, m);
}

void VariableStateFeedback::calc_outputs(const Context& context) const {
  const double* K = context.input(0);
  const double* x = context.input(1);
  const double* x0 = context.parameter(x0_);
  const double* u0 = context.parameter(u0_);
  double* u = context.output(0);
  const int n = inputs()[1].width, m = outputs()[0].width;
  for (int i = 0; i < m; ++i) {
    double sum = has_u0_ ? u0[i] : 0.0;
    for (int j = 0; j < n; ++j) sum -= K[i * n + j] * (has_x0_ ? x[j] - x0[j] : x[j]);
    u[i] = sum;
  }
}

void register_variable_state_feedback(BlockRegistry& registry) {
  registry.add({"variable_state_feedback", "control",
                "State feedback u = u0 - K (x - x0) whose gain K is an input signal (row-major), e.g. a "
                "lookup_table's gain schedule.",
                {{"K", "m n", "the gain, row-major: K[i][j] at element i n + j"}, {"x", "n", "the state"}},
                {{"u", "m = width(K) / width(x)", "the command"}},
                {{"x0", "vector (n)", "zeros", "operating-point state", "inherited"},
                 {"u0", "vector (m)", "zeros", "operating-point input; sets m", "inherited"}},
                "u = u0 - K (x - x0)"},
               [](const BlockParameters& p) {
                 return std::make_unique<VariableStateFeedback>(p.has("x0") ? p.vector("x0") : Eigen::VectorXd(),
                                                                p.has("u0") ? p.vector("u0") : Eigen::VectorXd());
               });
}

}  // namespace rigflow
