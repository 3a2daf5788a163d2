// chirp: a sine whose frequency sweeps from start_frequency at t = 0 to end_frequency at
// t = sweep_time, and keeps the same law afterwards (as scipy.signal.chirp does).
//   outputs: out (1)
//   parameters: amplitude, bias, start_frequency f0 (Hz), end_frequency f1 (Hz), sweep_time T (s),
//     sweep: linear | logarithmic
//   linear:      f(t) = f0 + (f1 - f0) t / T,  phase(t) = 2 pi (f0 t + (f1 - f0) t^2 / (2 T))
//   logarithmic: f(t) = f0 (f1 / f0)^(t / T), phase(t) = 2 pi f0 T ((f1 / f0)^(t / T) - 1) / ln(f1 / f0)
//   out = bias + amplitude * sin(phase(t))
#pragma once

#include "framework/registry.h"

namespace rigflow {

class Chirp : public Block {
 public:
  enum class Sweep { kLinear, kLogarithmic };
  Chirp(double amplitude, double bias, double start_frequency, double end_frequency, double sweep_time, Sweep sweep);
  std::string type_name() const override { return "chirp"; }
  void calc_outputs(const Context& context) const override;

  double phase(double t) const;  // rad

 private:
  double amplitude_, bias_, f0_, f1_, sweep_time_;
  Sweep sweep_;
};

void register_chirp(BlockRegistry& registry);

}  // namespace rigflow
