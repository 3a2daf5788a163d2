#include "hwio/hardware_block.h"

#include <numbers>
#include <stdexcept>

namespace rigflow::hwio {

void HardwareBlock::declare_channel(const std::string& input_name, const std::string& output_name, double period) {
  if (!(period > 0) || !std::isfinite(period)) throw std::invalid_argument("'period' must be positive");
  declare_input(input_name, 1);
  declare_output(output_name, 1, on_rig_ ? Feedthrough::kAll : Feedthrough::kNone);
  declare_discrete_state(Eigen::VectorXd::Zero(2));
  declare_sample_period(period);
}

double HardwareBlock::gaussian(std::uint64_t seed, std::uint64_t counter) {
  // splitmix64 of (seed, counter) gives two uniform numbers; Box-Muller makes them normal.
  auto mix = [](std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  const std::uint64_t a = mix(seed * 0x100000001B3ULL ^ (2 * counter));
  const std::uint64_t b = mix(seed * 0x100000001B3ULL ^ (2 * counter + 1));
  const double u1 = (static_cast<double>(a >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
  const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace rigflow::hwio
