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
  BlockJacobianPattern pattern;
  if (scalar_) {
    add_diagonal(pattern.output_input, outputs()[0].width);
    return pattern;
  }
  for (Eigen::Index r = 0; r < rows_; ++r)  // row-major, as k is stored
    for (Eigen::Index c = 0; c < cols_; ++c) pattern.output_input.emplace_back(static_cast<int>(r), static_cast<int>(c));
  return pattern;
}

void Gain::calc_jacobian(const Context& context, BlockJacobianValues& values) const {
  const double* k = context.parameter(k_);
  const int entries = scalar_ ? outputs()[0].width : static_cast<int>(rows_ * cols_);
  for (int i = 0; i < entries; ++i) values.output_input[i] = scalar_ ? k[0] : k[i];
}

void register_gain(BlockRegistry& registry) {
  registry.add({"gain", "math", "Multiplies by a scalar or a matrix.",
                {{"in", "inherited (scalar k) or cols(k)", "input"}},
                {{"out", "width of in, or rows(k)", "k * in"}},
                {{"k", "number or matrix", "", "the gain", "any"}}, "out = k * in", UnitFlow::kGain},
               [](const BlockParameters& p) { return std::make_unique<Gain>(p.matrix("k")); });
}

}  // namespace rigflow
