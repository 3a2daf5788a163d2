// pulse and square: periodic two-level sources whose edges are located exactly.
//   outputs: out (1)
//   pulse parameters: period (s), width (s, 0 < width < period), delay (s), low, high
//     out = high for delay + k*period <= t < delay + k*period + width (k = 0, 1, ...), else low
//   square parameters: amplitude, frequency (Hz), bias
//     out = bias + amplitude in the first half of each period from t = 0, bias - amplitude in
//     the second
//   mode: the number of edges passed (blocks/sources/timed_edges.h); odd means high.
//   zero crossing: t minus the time of the next edge.
#pragma once

#include "framework/registry.h"

namespace rigflow {

class Pulse : public Block {
 public:
  // The pulse block: levels `low` and `high` (tunable set-points, like step's).
  static std::unique_ptr<Pulse> pulse(double period, double width, double delay, double low, double high);
  // The square wave: bias ± amplitude (tunable), half a period each, starting high at t = 0.
  static std::unique_ptr<Pulse> square(double frequency, double amplitude, double bias);

  std::string type_name() const override { return square_ ? "square" : "pulse"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;

  // The time of edge `m` (0: the first rise, 1: the first fall, 2: the second rise, ...).
  double edge_time(int m) const { return delay_ + static_cast<double>(m / 2) * period_ + (m % 2) * width_; }

 private:
  Pulse(bool square, double period, double width, double delay);
  bool square_;
  double period_, width_, delay_;
  int first_level_ = 0, second_level_ = 0;  // pulse: low, high; square: bias, amplitude
};

void register_pulse(BlockRegistry& registry);
void register_square(BlockRegistry& registry);

}  // namespace rigflow
