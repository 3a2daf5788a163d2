#include "blocks/math/gain.h"

namespace rigflow {

Gain::Gain(const Eigen::MatrixXd& k) : rows_(k.rows()), cols_(k.cols()), scalar_(k.rows() == 1 && k.cols() == 1) {
  if (k.size() == 0) throw std::invalid_argument("'k' must not be empty");
  k_ = declare_parameter("k", row_major(k), /*tunable=*/true);
  if (scalar_) {
    declare_input("in", kInheritedWidth);
    declare_output("out", kInheritedWidth, Feedthrough::kAll);
  } else {
    declare_input("in", static_cast<int>(k.cols()));
    declare_output("out", static_cast<int>(k.rows()), Feedthrough::kAll);
  }
}

void Gain::calc_outputs(const Context& context) const {
  const double* in = context.input(0);
  double* out = context.output(0);
  if (scalar_) {
    const double k = context.parameter(k_)[0];
    const int n = outputs()[0].width;
    for (int i = 0; i < n; ++i) out[i] = k * in[i];
    return;
  }
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMajorMatrix> k(context.parameter(k_), rows_, cols_);
  Eigen::Map<Eigen::VectorXd>(out, rows_).noalias() = k * Eigen::Map<const Eigen::VectorXd>(in, cols_);
}

std::optional<BlockJacobianPattern> Gain::jacobian_pattern() const {
  if (!scalar_) return std::nullopt;
  BlockJacobianPattern pattern;
  add_diagonal(pattern.output_input, outputs()[0].width);
  return pattern;
}

void register_gain(BlockRegistry& registry) {
  registry.add({"gain", "math", "Multiplies by a scalar or a matrix.",
                {{"in", "inherited (scalar k) or cols(k)", "input"}},
                {{"out", "width of in, or rows(k)", "k * in"}},
                {{"k", "number or matrix", "", "the gain", "any"}}, "out = k * in", UnitFlow::kGain},
               [](const BlockParameters& p) { return std::make_unique<Gain>(p.matrix("k")); });
}

}  // namespace rigflow
