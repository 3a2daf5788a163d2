#include "blocks/sources/noise.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

namespace {

// SplitMix64's finaliser (Steele, Lea and Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014): a bijection of 64-bit words that mixes every input bit.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A uniform number in (0, 1] from 53 random bits.
double uniform(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 1.0) * 0x1.0p-53; }

}  // namespace

double Noise::standard_normal(std::uint64_t seed, int element, std::int64_t index) {
  const std::uint64_t stream = mix(seed ^ mix(static_cast<std::uint64_t>(element) + 0x632be59bd9b4e019ULL));
  const std::uint64_t counter = mix(stream ^ static_cast<std::uint64_t>(index));
  const double u1 = uniform(mix(counter)), u2 = uniform(mix(counter ^ 0xd1b54a32d192ed03ULL));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);  // Box–Muller
}

Noise::Noise(const Eigen::VectorXd& power, double period, std::uint64_t seed) : period_(period), seed_(seed) {
  if (power.size() == 0) throw std::invalid_argument("'power' must have at least one element");
  for (Eigen::Index i = 0; i < power.size(); ++i)
    if (!(std::isfinite(power[i]) && power[i] >= 0.0)) throw std::invalid_argument("'power' must not be negative");
  if (!(std::isfinite(period) && period > 0.0)) throw std::invalid_argument("'period' must be positive");
  deviation_ = (power / period).cwiseSqrt();
  declare_output("out", static_cast<int>(power.size()), Feedthrough::kNone);
  declare_sample_period(period);
}

void Noise::calc_outputs(const Context& context) const {
  const auto index = static_cast<std::int64_t>(std::llround(context.time() / period_));
  double* out = context.output(0);
  for (Eigen::Index i = 0; i < deviation_.size(); ++i)
    out[i] = deviation_[i] * standard_normal(seed_, static_cast<int>(i), index);
}

void register_noise(BlockRegistry& registry) {
  registry.add({"noise", "sources",
                "Band-limited white noise: Gaussian samples of variance power/period, held for a period; seeded, reproducible.",
                {}, {{"out", "width of power", "the noise"}},
                {{"power", "number or vector", "", "power spectral density per element (unit^2/Hz)", "any"},
                 {"period", "number (s)", "", "time between samples (sets the bandwidth, about 1/(2 period))", "s"},
                 {"seed", "integer", "", "the stream: the same seed gives the same noise in every run", "none"}},
                "out[k] = sqrt(power/period) * n[k], n[k] standard normal from (seed, element, k); held for a period"},
               [](const BlockParameters& p) {
                 if (!p.has("seed"))
                   p.fail("", "a noise block needs a 'seed', so that its runs can be repeated");
                 const int seed = p.integer("seed");
                 if (seed < 0) p.fail("seed", "'seed' must not be negative");
                 return std::make_unique<Noise>(p.vector("power"), p.number("period"), static_cast<std::uint64_t>(seed));
               });
}

}  // namespace rigflow
