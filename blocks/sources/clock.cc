#include "blocks/sources/clock.h"

namespace rigflow {

Clock::Clock() { declare_output("out", 1, Feedthrough::kNone); }

void Clock::calc_outputs(const Context& context) const { context.output(0)[0] = context.time(); }

void register_clock(BlockRegistry& registry) {
  registry.add({"clock", "sources", "The simulation time.", {}, {{"out", "1", "t (s)"}}, {}, "out = t"},
               [](const BlockParameters&) { return std::make_unique<Clock>(); });
}

}  // namespace rigflow
