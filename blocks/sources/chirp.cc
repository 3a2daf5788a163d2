#include "blocks/sources/chirp.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

Chirp::Chirp(double amplitude, double bias, double start_frequency, double end_frequency, double sweep_time,
             Sweep sweep)
    : amplitude_(amplitude), bias_(bias), f0_(start_frequency), f1_(end_frequency), sweep_time_(sweep_time),
      sweep_(sweep) {
  if (!(std::isfinite(sweep_time) && sweep_time > 0.0)) throw std::invalid_argument("'sweep_time' must be positive");
  if (!(std::isfinite(f0_) && std::isfinite(f1_) && f0_ >= 0.0 && f1_ >= 0.0))
    throw std::invalid_argument("'start_frequency' and 'end_frequency' must not be negative");
  if (sweep == Sweep::kLogarithmic && !(f0_ > 0.0 && f1_ > 0.0))
    throw std::invalid_argument("a logarithmic sweep needs positive 'start_frequency' and 'end_frequency'");
  declare_output("out", 1, Feedthrough::kNone);
}

double Chirp::phase(double t) const {
  if (sweep_ == Sweep::kLinear) return 2.0 * M_PI * (f0_ * t + 0.5 * (f1_ - f0_) * t * t / sweep_time_);
  const double ratio = f1_ / f0_;
  // Without a change of frequency the logarithmic law is a plain sine (and the formula 0/0).
  if (std::abs(std::log(ratio)) < 1e-12) return 2.0 * M_PI * f0_ * t;
  return 2.0 * M_PI * f0_ * sweep_time_ * (std::pow(ratio, t / sweep_time_) - 1.0) / std::log(ratio);
}

void Chirp::calc_outputs(const Context& context) const {
  context.output(0)[0] = bias_ + amplitude_ * std::sin(phase(context.time()));
}

void register_chirp(BlockRegistry& registry) {
  registry.add({"chirp", "sources", "A swept sine: the frequency goes from start_frequency to end_frequency in sweep_time.",
                {}, {{"out", "1", "the swept sine"}},
                {{"amplitude", "number", "1", "peak deviation from bias", "inherited"},
                 {"bias", "number", "0", "offset added to the sweep", "inherited"},
                 {"start_frequency", "number (Hz)", "0.1", "frequency at t = 0", "Hz"},
                 {"end_frequency", "number (Hz)", "10", "frequency at t = sweep_time (the law continues after it)", "Hz"},
                 {"sweep_time", "number (s)", "10", "time to reach end_frequency", "s"},
                 {"sweep", "one of: linear, logarithmic", "linear", "how the frequency moves between the two", "none"}},
                "out = bias + amplitude * sin(phase(t)); linear: phase = 2*pi*(f0*t + (f1 - f0)*t^2/(2*T)); "
                "logarithmic: phase = 2*pi*f0*T*((f1/f0)^(t/T) - 1)/ln(f1/f0)",
                UnitFlow::kFromParameter, "amplitude, bias"},
               [](const BlockParameters& p) {
                 p.require_alike({"amplitude", "bias"});
                 const std::string sweep = p.text("sweep", "linear");
                 if (sweep != "linear" && sweep != "logarithmic")
                   p.fail("sweep", "'sweep' must be linear or logarithmic, not '" + sweep + "'");
                 return std::make_unique<Chirp>(p.number("amplitude", 1.0), p.number("bias", 0.0),
                                                p.number("start_frequency", 0.1), p.number("end_frequency", 10.0),
                                                p.number("sweep_time", 10.0),
                                                sweep == "linear" ? Chirp::Sweep::kLinear : Chirp::Sweep::kLogarithmic);
               });
}

}  // namespace rigflow
