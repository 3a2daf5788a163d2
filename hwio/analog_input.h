// analog_input: a voltage (or any physical quantity) read through an ADC.
//   inputs: in (offline, the true value, SI)
//   outputs: out (the measured value, SI)
//   parameters: scale (SI per count, > 0), offset (value at count 0, default 0),
//               bits (ADC resolution, 1..24, default 12), period (s),
//               noise (counts, standard deviation, default 0), seed, and the sensor model
//               (hardware_block.h): noise_density, bias (the input's unit), bias_drift, delay
//   equations (offline), at each hit t_k, with b_k the bias and w_k the white noise:
//     raw_k = clamp(round((in(t_k) + b_k + w_k - offset) / scale + noise * n_k), 0, 2^bits - 1)
//     out(t_k) = raw_{k-delay} * scale + offset                         On the rig: out = in.
#pragma once

#include "hwio/hardware_block.h"

namespace rigflow::hwio {

class AnalogInput : public HardwareBlock {
 public:
  AnalogInput(double scale, double offset, int bits, double period, double noise = 0.0, std::uint64_t seed = 1,
              Placement placement = Placement::kModel, const SensorModel& model = {});
  std::string type_name() const override { return "analog_input"; }
  void calc_outputs(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;
  double physical_per_count() const override { return scale_; }

 private:
  double scale_, offset_, full_scale_, noise_;
  std::uint64_t seed_;
};

void register_analog_input(BlockRegistry& registry);

}  // namespace rigflow::hwio
