// What every hwio block shares. Offline a hwio block is a discrete sensor or actuator model:
// at each sample hit it converts the physical value to the raw integer the device would
// produce (range saturation, quantisation, optional seeded noise) and outputs the value
// converted back from the raw one sampled at the previous hit (a delay of one sample).
// On the rig (set_on_rig) the hardware already has those effects, so the block passes its
// input straight through; the rig file binds the hardware's channels to the ports of the
// blocks it replaces (docs/rig.md).
#pragma once

#include <cmath>
#include <cstdint>

#include "framework/registry.h"

namespace rigflow::hwio {

class HardwareBlock : public Block {
 public:
  void set_on_rig(bool on_rig) { on_rig_ = on_rig; }
  bool on_rig() const { return on_rig_; }

 protected:
  // Declares input `input_name`, output `output_name` (width 1, no direct feedthrough offline),
  // the sample period, and the discrete state [last raw sample, noise draw counter].
  void declare_channel(const std::string& input_name, const std::string& output_name, double period);
  // Standard normal draw number `counter` of the stream `seed` (counter-based: replayable).
  static double gaussian(std::uint64_t seed, std::uint64_t counter);
  // Offline: out = to_physical(previous raw). On the rig: out = in.
  template <typename ToPhysical>
  void output_channel(const Context& context, ToPhysical to_physical) const {
    context.output(0)[0] = on_rig_ ? context.input(0)[0] : to_physical(context.discrete_state()[0]);
  }
  // Offline: stores to_raw(in, noise) for the next hit, noise being a standard normal draw
  // when `seeded` (0 otherwise).
  template <typename ToRaw>
  void sample_channel(const Context& context, bool seeded, std::uint64_t seed, ToRaw to_raw) const {
    if (on_rig_) return;
    double* state = context.discrete_state();
    const double noise = seeded ? gaussian(seed, static_cast<std::uint64_t>(state[1])) : 0.0;
    state[0] = to_raw(context.input(0)[0], noise);
    state[1] += 1.0;
  }

 private:
  bool on_rig_ = false;
};

}  // namespace rigflow::hwio
