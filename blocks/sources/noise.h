// noise: band-limited white noise. A new Gaussian sample every `period`, held in between, of
// variance power / period, so that below about 1 / (2 period) its power spectral density is
// `power` (the convention of Simulink's Band-Limited White Noise).
//   outputs: out (width of `power`)
//   parameters: power (PSD per element, unit^2/Hz), period (s), seed (required)
// Each sample is a pure function of (seed, element, sample index): a counter-based generator
// (SplitMix64, then Box–Muller) keeps no state, so a run gives the same noise in any thread, on
// any MPI rank, on a replay, and whatever other blocks there are.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "framework/registry.h"

namespace rigflow {

class Noise : public Block {
 public:
  Noise(const Eigen::VectorXd& power, double period, std::uint64_t seed);
  std::string type_name() const override { return "noise"; }
  void calc_outputs(const Context& context) const override;

  // A standard normal sample: element `element`, sample `index`, of the stream `seed`.
  static double standard_normal(std::uint64_t seed, int element, std::int64_t index);

 private:
  Eigen::VectorXd deviation_;  // sqrt(power / period) per element
  double period_;
  std::uint64_t seed_;
};

void register_noise(BlockRegistry& registry);

}  // namespace rigflow
