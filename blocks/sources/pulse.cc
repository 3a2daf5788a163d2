#include "blocks/sources/pulse.h"

#include <cmath>
#include <stdexcept>

#include "blocks/sources/timed_edges.h"

namespace rigflow {

Pulse::Pulse(bool square, double period, double width, double delay)
    : square_(square), period_(period), width_(width), delay_(delay) {
  if (!(std::isfinite(period) && period > 0.0)) throw std::invalid_argument("'period' must be positive");
  if (!(width > 0.0 && width < period))
    throw std::invalid_argument("'width' must lie strictly between 0 and the period (" + std::to_string(period) + " s)");
  if (!(std::isfinite(delay) && delay >= 0.0)) throw std::invalid_argument("'delay' must not be negative");
  declare_output("out", 1, Feedthrough::kNone);
  declare_zero_crossings(1);
  declare_modes(1);
}

std::unique_ptr<Pulse> Pulse::pulse(double period, double width, double delay, double low, double high) {
  std::unique_ptr<Pulse> block(new Pulse(false, period, width, delay));
  block->first_level_ = block->declare_parameter("low", Eigen::VectorXd::Constant(1, low), /*tunable=*/true);
  block->second_level_ = block->declare_parameter("high", Eigen::VectorXd::Constant(1, high), /*tunable=*/true);
  return block;
}

std::unique_ptr<Pulse> Pulse::square(double frequency, double amplitude, double bias) {
  if (!(std::isfinite(frequency) && frequency > 0.0)) throw std::invalid_argument("'frequency' must be positive");
  const double period = 1.0 / frequency;
  std::unique_ptr<Pulse> block(new Pulse(true, period, 0.5 * period, 0.0));
  block->first_level_ = block->declare_parameter("bias", Eigen::VectorXd::Constant(1, bias), /*tunable=*/true);
  block->second_level_ = block->declare_parameter("amplitude", Eigen::VectorXd::Constant(1, amplitude), /*tunable=*/true);
  return block;
}

void Pulse::calc_outputs(const Context& context) const {
  const bool high = context.modes()[0] % 2 == 1;
  const double first = context.parameter(first_level_)[0], second = context.parameter(second_level_)[0];
  context.output(0)[0] = square_ ? first + (high ? second : -second) : (high ? second : first);
}

void Pulse::calc_zero_crossings(const Context& context) const {
  context.zero_crossings()[0] = context.time() - edge_time(context.modes()[0]);
}

void Pulse::update_modes(const Context& context) const {
  const double t = context.time();
  const double periods = std::floor((t - delay_) / period_);
  const double estimate = 2.0 * periods + ((t - delay_ - periods * period_) >= width_ ? 1.0 : 0.0);
  context.modes()[0] = edges_passed(t, estimate, [this](int m) { return edge_time(m); });
}

void register_pulse(BlockRegistry& registry) {
  registry.add({"pulse", "sources", "Periodic pulses between `low` and `high`; every edge is located exactly.",
                {}, {{"out", "1", "the pulse train"}},
                {{"period", "number (s)", "1", "time from one rising edge to the next", "s"},
                 {"width", "number (s)", "half the period", "how long each pulse stays high (0 < width < period)", "s"},
                 {"delay", "number (s)", "0", "time of the first rising edge", "s"},
                 {"low", "number", "0", "value between pulses", "inherited"},
                 {"high", "number", "1", "value during a pulse", "inherited"}},
                "out = high for delay + k*period <= t < delay + k*period + width, k = 0, 1, ...; low otherwise",
                UnitFlow::kFromParameter, "high, low"},
               [](const BlockParameters& p) {
                 p.require_alike({"high", "low"});
                 const double period = p.number("period", 1.0);
                 return Pulse::pulse(period, p.number("width", 0.5 * period), p.number("delay", 0.0),
                                     p.number("low", 0.0), p.number("high", 1.0));
               });
}

void register_square(BlockRegistry& registry) {
  registry.add({"square", "sources", "A square wave, bias ± amplitude, high first; every edge is located exactly.",
                {}, {{"out", "1", "the wave"}},
                {{"amplitude", "number", "1", "deviation from bias in each half period", "inherited"},
                 {"frequency", "number (Hz)", "1", "cycles per second", "Hz"},
                 {"bias", "number", "0", "the wave's mean", "inherited"}},
                "out = bias + amplitude for k/f <= t < (k + 1/2)/f, bias - amplitude for (k + 1/2)/f <= t < (k + 1)/f",
                UnitFlow::kFromParameter, "amplitude, bias"},
               [](const BlockParameters& p) {
                 p.require_alike({"amplitude", "bias"});
                 return Pulse::square(p.number("frequency", 1.0), p.number("amplitude", 1.0), p.number("bias", 0.0));
               });
}

}  // namespace rigflow
