// What every hwio block shares. Offline a hwio block is a discrete sensor or actuator model:
// at each sample hit it converts the physical value to the raw integer the device would
// produce (range saturation, quantisation, optional seeded noise) and outputs the value
// converted back from the raw one sampled at the previous hit (a delay of one sample).
// On the rig (a diagram built with BuildOptions::on_rig, as `rigflow rt` and `rigflow replay`
// build theirs) the hardware already has those effects, so the block passes its input straight
// through, and declares that direct feedthrough: the schedule computes it after its source, in
// the same tick, whatever the order of the blocks in the file. The rig file binds the
// hardware's channels to the ports of the blocks it replaces (docs/rig.md).
#pragma once

#include <cmath>
#include <cstdint>

#include "framework/registry.h"

namespace rigflow::hwio {

// Whether an hwio block models its device (offline) or stands for the real one (on the rig).
enum class Placement { kModel, kOnRig };
// The placement a diagram is being built for.
inline Placement placement_of(const BlockParameters& parameters) {
  return parameters.build_options().on_rig ? Placement::kOnRig : Placement::kModel;
}

class HardwareBlock : public Block {
 public:
  bool on_rig() const { return on_rig_; }

 protected:
  explicit HardwareBlock(Placement placement) : on_rig_(placement == Placement::kOnRig) {}
  // Declares input `input_name`, output `output_name` (width 1; direct feedthrough on the rig
  // only), the sample period, and the discrete state [last raw sample, noise draw counter].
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
  const bool on_rig_;
};

}  // namespace rigflow::hwio
