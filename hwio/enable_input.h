// enable_input: a digital enable / emergency-stop switch.
//   inputs: in (offline, the switch level: > 0.5 is high)
//   outputs: enabled (1 when the drive may run, else 0)
//   parameters: stop_when_low (boolean, default true: the e-stop opens the circuit, so a
//               broken wire, reading low, also means "stop"), period (s)
//   equations (offline): level_k = in(t_k) > 0.5; enabled(t_k) = (level_{k-1} == stop_when_low)
//                        (one sample late). On the rig: enabled = in.
#pragma once

#include "hwio/hardware_block.h"

namespace rigflow::hwio {

class EnableInput : public HardwareBlock {
 public:
  EnableInput(bool stop_when_low, double period, Placement placement = Placement::kModel);
  std::string type_name() const override { return "enable_input"; }
  void calc_outputs(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;

 private:
  bool stop_when_low_;
};

void register_enable_input(BlockRegistry& registry);

}  // namespace rigflow::hwio
