// rate_gyro_input: an analog rate gyro read through an ADC.
//   inputs: rate (rad/s; offline, the true angular rate)
//   outputs: out (rad/s; the measured rate)
//   parameters: scale (rad/s per count, > 0), bias (counts at zero rate, default 0),
//               range (rad/s, > 0: the gyro saturates at +-range), period (s),
//               noise (counts, standard deviation, default 0), seed
//   equations (offline), at each hit t_k:
//     raw_k = round(clamp(rate(t_k), -range, range) / scale + bias + noise * n_k)
//     out(t_k) = (raw_{k-1} - bias) * scale          (one sample late). On the rig: out = rate.
#pragma once

#include "hwio/hardware_block.h"

namespace rigflow::hwio {

class RateGyroInput : public HardwareBlock {
 public:
  RateGyroInput(double scale, double bias, double range, double period, double noise = 0.0, std::uint64_t seed = 1, Placement placement = Placement::kModel);
  std::string type_name() const override { return "rate_gyro_input"; }
  void calc_outputs(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;

 private:
  double scale_, bias_, range_, noise_;
  std::uint64_t seed_;
};

void register_rate_gyro_input(BlockRegistry& registry);

}  // namespace rigflow::hwio
