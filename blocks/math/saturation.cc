#include "blocks/math/saturation.h"

#include <cmath>

#include "blocks/math/elementwise_limits.h"

namespace rigflow {

Saturation::Saturation(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) : lower_(lower), upper_(upper) {
  const int width = width_of_limits(lower, upper, "lower", "upper");
  declare_input("in", width);
  declare_output("out", width, Feedthrough::kAll);
  if (width != kInheritedWidth) set_width(width);
}

void Saturation::set_width(int width) {
  lower_ = broadcast_limit(lower_, width);
  upper_ = broadcast_limit(upper_, width);
  declare_zero_crossings(2 * width);
  declare_modes(width);
}

void Saturation::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  set_width(inputs()[0].width);
}

void Saturation::calc_outputs(const Context& context) const {
  const double* in = context.input(0);
  const int* mode = context.modes();
  double* out = context.output(0);
  const int n = outputs()[0].width;
  // The frozen mode picks the branch, not a comparison with the limit: see the header.
  for (int i = 0; i < n; ++i) out[i] = mode[i] == kBelow ? lower_[i] : mode[i] == kAbove ? upper_[i] : in[i];
}

void Saturation::calc_zero_crossings(const Context& context) const {
  const double* in = context.input(0);
  double* z = context.zero_crossings();
  const int n = outputs()[0].width;
  // An infinite limit (possible from C++) is never crossed; keep the function finite.
  for (int i = 0; i < n; ++i) {
    z[2 * i] = std::isfinite(lower_[i]) ? in[i] - lower_[i] : 1.0;
    z[2 * i + 1] = std::isfinite(upper_[i]) ? in[i] - upper_[i] : -1.0;
  }
}

std::optional<BlockJacobianPattern> Saturation::jacobian_pattern() const {
  BlockJacobianPattern p;
  add_diagonal(p.output_input, outputs()[0].width);
  return p;
}

void Saturation::calc_jacobian(const Context& context, BlockJacobianValues& values) const {
  const int* mode = context.modes();
  for (int i = 0; i < outputs()[0].width; ++i) values.output_input[i] = mode[i] == kLinear ? 1.0 : 0.0;
}

void Saturation::update_modes(const Context& context) const {
  const double* in = context.input(0);
  int* mode = context.modes();
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) mode[i] = band_mode(in[i], lower_[i], upper_[i], mode[i]);
}

void Saturation::on_zero_crossing(const Context& context, int index, int direction) const {
  context.modes()[index / 2] = band_mode_after(index, direction);
}

void register_saturation(BlockRegistry& registry) {
  registry.add({"saturation", "math", "Clips each element to [lower, upper]; the corners are located exactly.",
                {{"in", "length of a vector limit, else inherited", "input"}},
                {{"out", "width of in", "the clipped input"}},
                {{"lower", "number or vector", "", "lower limit (one for all elements, or one per element)", "inherited"},
                 {"upper", "number or vector", "", "upper limit (one for all elements, or one per element)", "inherited"}},
                "out = min(max(in, lower), upper), per element", UnitFlow::kSameAsInputs},
               [](const BlockParameters& p) {
                 p.require_alike({"lower", "upper"});
                 return std::make_unique<Saturation>(p.vector("lower"), p.vector("upper"));
               });
}

}  // namespace rigflow
