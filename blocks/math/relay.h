// relay: an on/off switch with hysteresis, per element. It turns on when its input rises past
// `on_point` and off when it falls past `off_point` (off_point <= on_point); in between it keeps
// its state. It starts on only if the input starts above on_point.
//   inputs: in (inherited)
//   outputs: out (width of in): on_value while on, off_value while off
//   modes (one per element): 0 off, 1 on — frozen while integrating
//   zero crossings (two per element): in - on_point while off (rising: on), in - off_point while
//   on (falling: off); each is a constant while the relay is in the other state.
#pragma once

#include <vector>

#include "framework/registry.h"

namespace rigflow {

class Relay : public Block {
 public:
  Relay(double on_point, double off_point, double on_value, double off_value);
  std::string type_name() const override { return "relay"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;

  enum Mode { kOff = 0, kOn = 1 };

 private:
  double on_point_, off_point_;
  int on_value_, off_value_;  // tunable parameter indices
};

void register_relay(BlockRegistry& registry);

}  // namespace rigflow
