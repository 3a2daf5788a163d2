// rate_gyro_input: an analog rate gyro read through an ADC.
//   inputs: rate (rad/s; offline, the true angular rate)
//   outputs: out (rad/s; the measured rate)
//   parameters: scale (rad/s per count, > 0), zero (counts at zero rate, default 0),
//               range (rad/s, > 0: the gyro saturates at +-range), period (s),
//               noise (counts, standard deviation, default 0), seed, and the sensor model
//               (hardware_block.h): noise_density, bias (rad/s), bias_drift, delay
//   equations (offline), at each hit t_k, with b_k the bias and w_k the white noise:
//     raw_k = round(clamp(rate(t_k) + b_k + w_k, -range, range) / scale + zero + noise * n_k)
//     out(t_k) = (raw_{k-delay} - zero) * scale                         On the rig: out = rate.
#pragma once

#include "hwio/hardware_block.h"

namespace rigflow::hwio {

class RateGyroInput : public HardwareBlock {
 public:
  RateGyroInput(double scale, double zero, double range, double period, double noise = 0.0, std::uint64_t seed = 1,
                Placement placement = Placement::kModel, const SensorModel& model = {});
  std::string type_name() const override { return "rate_gyro_input"; }
  void calc_outputs(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;
  double physical_per_count() const override { return scale_; }

 private:
  double scale_, zero_, range_, noise_;
  std::uint64_t seed_;
};

void register_rate_gyro_input(BlockRegistry& registry);

}  // namespace rigflow::hwio
