#include "blocks/math/quantizer.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

Quantizer::Quantizer(double interval, Rounding rounding) {
  if (!(interval > 0.0) || !std::isfinite(interval))
    throw std::invalid_argument("'interval' must be a positive finite number");
  levels_.q = interval;
  levels_.offset = rounding == Rounding::kRound ? 0.5 : 0.0;
  declare_input("in", kInheritedWidth);
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
}

void Quantizer::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  declare_zero_crossings(2 * inputs()[0].width);
  declare_modes(inputs()[0].width);
}

void Quantizer::calc_outputs(const Context& context) const {
  const int* mode = context.modes();
  double* out = context.output(0);
  const int n = outputs()[0].width;
  // The frozen level, not the input's: the output may only jump at an event.
  for (int i = 0; i < n; ++i) out[i] = levels_.q * static_cast<double>(mode[i]);
}

void Quantizer::calc_zero_crossings(const Context& context) const {
  const double* in = context.input(0);
  const int* mode = context.modes();
  double* z = context.zero_crossings();
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) levels_.crossings(in[i], mode[i], z + 2 * i);
}

void Quantizer::update_modes(const Context& context) const {
  const double* in = context.input(0);
  int* mode = context.modes();
  const int n = outputs()[0].width;
  for (int i = 0; i < n; ++i) mode[i] = levels_.level_of(in[i], mode[i]);
}

void register_quantizer(BlockRegistry& registry) {
  registry.add({"quantizer", "math",
                "Rounds each element to a multiple of the interval (round or floor); the jumps between levels are located exactly.",
                {{"in", "inherited", "input"}},
                {{"out", "width of in", "the quantised input"}},
                {{"interval", "number", "", "quantisation interval q (> 0)", "inherited"},
                 {"mode", "one of: round, floor", "round", "round: nearest level (ties away from zero); floor: the level below", "none"}},
                "out = q * round(in / q) or q * floor(in / q), per element", UnitFlow::kSameAsInputs},
               [](const BlockParameters& p) {
                 const double interval = p.number("interval");
                 if (!(interval > 0.0)) p.fail("interval", "'interval' must be positive");
                 const std::string mode = p.text("mode", "round");
                 if (mode != "round" && mode != "floor") p.fail("mode", "'mode' must be round or floor, got '" + mode + "'");
                 return std::make_unique<Quantizer>(interval, mode == "round" ? Quantizer::Rounding::kRound
                                                                              : Quantizer::Rounding::kFloor);
               });
}

}  // namespace rigflow
