#include "hwio/enable_input.h"

namespace rigflow::hwio {

EnableInput::EnableInput(bool stop_when_low, double period, Placement placement)
    : HardwareBlock(placement), stop_when_low_(stop_when_low) {
  declare_channel("in", "enabled", period);
}

void EnableInput::calc_outputs(const Context& context) const {
  // Until the first sample the state is 0, a low level: with stop_when_low that means "stopped".
  output_channel(context, [this](double level) { return (level > 0.5) == stop_when_low_ ? 1.0 : 0.0; });
}

void EnableInput::update_discrete_state(const Context& context) const {
  sample_channel(context, false, 0, [](double in, double) { return in > 0.5 ? 1.0 : 0.0; });
}

void register_enable_input(BlockRegistry& registry) {
  registry.add({"enable_input", "hwio", "Digital enable / e-stop input, one sample late.",
                {{"in", "1", "switch level, offline (> 0.5 is high)"}},
                {{"enabled", "1", "1 when the drive may run"}},
                {{"stop_when_low", "boolean", "true", "true: a low level (or a broken wire) means stop", "none"},
                 {"period", "number", "", "sample period (s)", "s"}},
                "enabled = ((level_prev > 0.5) == stop_when_low)"},
               [](const BlockParameters& p) {
                 return std::make_unique<EnableInput>(p.boolean("stop_when_low", true), p.number("period"),
                                                      placement_of(p));
               });
}

}  // namespace rigflow::hwio
