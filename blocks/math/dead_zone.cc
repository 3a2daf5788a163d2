#include "blocks/math/dead_zone.h"

#include "blocks/math/elementwise_limits.h"

namespace rigflow {

DeadZone::DeadZone(const Eigen::VectorXd& start, const Eigen::VectorXd& end) : start_(start), end_(end) {
  const int width = width_of_limits(start, end, "start", "end");
  declare_input("in", width);
  declare_output("out", width, Feedthrough::kAll);
  if (width != kInheritedWidth) set_width(width);
}

void DeadZone::set_width(int width) {
  start_ = broadcast_limit(start_, width);
  end_ = broadcast_limit(end_, width);
  declare_zero_crossings(2 * width);
  declare_modes(width);
}

void DeadZone::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  set_width(inputs()[0].width);
}

void DeadZone::calc_outputs(const Context& context) const {
  const double* in = context.input(0);
  const int* mode = context.modes();
  double* out = context.output(0);
  const int n = outputs()[0].width;
  // The frozen mode picks the branch, so each branch stays smooth while the solver probes past
  // a band edge; the zero crossing then stops it on the edge.
  for (int i = 0; i < n; ++i)
    out[i] = mode[i] == kBelow ? in[i] - start_[i] : mode[i] == kAbove ? in[i] - end_[i] : 0.0;
}

void DeadZone::calc_zero_crossings(const Context& context) const {
  const double* in = context.input(0);
  double* z = context.zero_crossings();
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) {
    z[2 * i] = in[i] - start_[i];
    z[2 * i + 1] = in[i] - end_[i];
  }
}

void DeadZone::update_modes(const Context& context) const {
  const double* in = context.input(0);
  int* mode = context.modes();
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) mode[i] = band_mode(in[i], start_[i], end_[i], mode[i]);
}

void DeadZone::on_zero_crossing(const Context& context, int index, int direction) const {
  context.modes()[index / 2] = band_mode_after(index, direction);
}

void register_dead_zone(BlockRegistry& registry) {
  registry.add({"dead_zone", "math", "Zero inside [start, end], shifted input outside; band edges located exactly.",
                {{"in", "length of a vector band edge, else inherited", "input"}},
                {{"out", "width of in", "the input with the band removed"}},
                {{"start", "number or vector", "", "lower edge of the dead band", "inherited"},
                 {"end", "number or vector", "", "upper edge of the dead band", "inherited"}},
                "out = in - start (in < start), 0 (start <= in <= end), in - end (in > end), per element", UnitFlow::kSameAsInputs},
               [](const BlockParameters& p) {
                 p.require_alike({"start", "end"});
                 return std::make_unique<DeadZone>(p.vector("start"), p.vector("end"));
               });
}

}  // namespace rigflow
