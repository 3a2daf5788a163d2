// sine: a sine wave.
//   outputs: out (1)
//   parameters: amplitude (default 1), frequency (in Hz, i.e. cycles per second; default 1),
//               phase (rad, default 0; "90 deg" works), bias (default 0)
//   equation: out = bias + amplitude * sin(2*pi*frequency*t + phase)
// `frequency` is in Hz. Units are only scaled, not checked, so "6.28 rad/s" or "60 rpm" would be
// read as a number of Hz (2*pi too fast): give cycles per second.
#pragma once

#include "framework/registry.h"

namespace rigflow {

class Sine : public Block {
 public:
  Sine(double amplitude, double frequency, double phase, double bias);
  std::string type_name() const override { return "sine"; }
  void calc_outputs(const Context& context) const override;

 private:
  double amplitude_, angular_frequency_, phase_, bias_;
};

void register_sine(BlockRegistry& registry);

}  // namespace rigflow
