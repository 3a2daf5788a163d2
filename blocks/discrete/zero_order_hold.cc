#include "blocks/discrete/zero_order_hold.h"

namespace rigflow {

ZeroOrderHold::ZeroOrderHold(double period, double offset) {
  declare_input("in", kInheritedWidth);
  declare_output("out", kInheritedWidth, Feedthrough::kAll);
  declare_sample_period(period, offset);
}

void ZeroOrderHold::calc_outputs(const Context& context) const {
  const double* in = context.input(0);
  double* out = context.output(0);
  const int width = outputs()[0].width;
  for (int i = 0; i < width; ++i) out[i] = in[i];
}

void register_zero_order_hold(BlockRegistry& registry) {
  registry.add({"zero_order_hold", "discrete", "Samples its input every `period` and holds it in between.",
                {{"in", "inherited", "the signal to sample"}},
                {{"out", "width of in", "the held sample"}},
                {{"period", "number (s)", "", "sample period, > 0", "s"},
                 {"offset", "number (s)", "0", "time of the first hit, in [0, period)", "s"}},
                "out(t) = in(offset + k*period) for offset + k*period <= t < offset + (k+1)*period", UnitFlow::kSameAsInputs},
               [](const BlockParameters& p) {
                 return std::make_unique<ZeroOrderHold>(p.number("period"), p.number("offset", 0.0));
               });
}

}  // namespace rigflow
