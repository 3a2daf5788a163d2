// encoder_input: an incremental encoder read by the rig.
//   inputs: angle (rad; offline, the true angle of the measured joint)
//   outputs: out (rad; the measured angle)
//   parameters: counts_per_revolution (of the encoder shaft, > 0), gear_ratio (encoder shaft
//               turns per joint turn, default 1), sign (+1 or -1, default +1), offset (rad,
//               default 0), period (s), noise (counts, standard deviation, default 0), seed,
//               centre (default false), and the sensor model (hardware_block.h): noise_density,
//               bias (rad), bias_drift, delay
//   equations (offline), at each hit t_k, with b_k the bias and w_k the white noise:
//     raw_k = floor(sign * (angle(t_k) + b_k + w_k - offset) * counts_per_revolution * gear_ratio / (2 pi) + noise * n_k)
//     out(t_k) = sign * (raw_{k-delay} + c) * 2 pi / (counts_per_revolution * gear_ratio) + offset
//   (n_k standard normal, seeded; c = 0, or 1/2 with centre: true). On the rig: out = angle.
//   An incremental encoder counts edges, so the floor reading (c = 0) is the start of the count's
//   interval: on average half a count below the true angle. centre: true reports the interval's
//   middle, without that bias (docs/rig.md, "Encoder quantisation bias").
#pragma once

#include "hwio/hardware_block.h"

namespace rigflow::hwio {

class EncoderInput : public HardwareBlock {
 public:
  EncoderInput(double counts_per_revolution, double gear_ratio, int sign, double offset, double period,
               double noise = 0.0, std::uint64_t seed = 1, Placement placement = Placement::kModel,
               const SensorModel& model = {}, bool centre = false);
  std::string type_name() const override { return "encoder_input"; }
  void calc_outputs(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;
  double radians_per_count() const { return radians_per_count_; }
  double physical_per_count() const override { return radians_per_count_; }

 private:
  double radians_per_count_;
  int sign_;
  double offset_, noise_;
  double count_shift_;  // added to the count before scaling: 0 (floor) or 0.5 (centre)
  std::uint64_t seed_;
};

void register_encoder_input(BlockRegistry& registry);

}  // namespace rigflow::hwio
