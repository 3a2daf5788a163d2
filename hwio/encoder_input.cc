#include "hwio/encoder_input.h"

#include <numbers>
#include <stdexcept>

namespace rigflow::hwio {

EncoderInput::EncoderInput(double counts_per_revolution, double gear_ratio, int sign, double offset, double period,
                           double noise, std::uint64_t seed, Placement placement, const SensorModel& model,
                           bool centre)
    : HardwareBlock(placement), sign_(sign), offset_(offset), noise_(noise), count_shift_(centre ? 0.5 : 0.0),
      seed_(seed) {
  if (!(counts_per_revolution > 0)) throw std::invalid_argument("'counts_per_revolution' must be positive");
  if (!(gear_ratio > 0)) throw std::invalid_argument("'gear_ratio' must be positive");
  if (sign != 1 && sign != -1) throw std::invalid_argument("'sign' must be +1 or -1");
  if (noise < 0) throw std::invalid_argument("'noise' must not be negative");
  radians_per_count_ = 2.0 * std::numbers::pi / (counts_per_revolution * gear_ratio);
  declare_sensor("angle", "out", period, model);
}

void EncoderInput::calc_outputs(const Context& context) const {
  output_sensor(context, [this](double raw) { return sign_ * (raw + count_shift_) * radians_per_count_ + offset_; });
}

void EncoderInput::update_discrete_state(const Context& context) const {
  sample_sensor(context, noise_ > 0, seed_, [this](double angle, double normal) {
    return std::floor(sign_ * (angle - offset_) / radians_per_count_ + noise_ * normal);
  });
}

void register_encoder_input(BlockRegistry& registry) {
  std::vector<ParameterDoc> parameters = {
      {"counts_per_revolution", "number", "", "counts per encoder-shaft revolution", "1"},
      {"gear_ratio", "number", "1", "encoder-shaft turns per joint turn", "1"},
      {"sign", "integer", "1", "+1 or -1: counting direction", "1"},
      {"offset", "number", "0", "angle at zero counts (rad)", "rad"},
      {"period", "number", "", "sample period (s)", "s"},
      {"noise", "number", "0", "standard deviation of added noise, in counts", "1"},
      {"seed", "integer", "1", "seed of the noise and of the bias drift", "1"},
      {"centre", "boolean", "false",
       "report the middle of the count's interval; the default floor reading (the edge counted) sits half a "
       "count below the true angle on average",
       "none"}};
  for (ParameterDoc& doc : sensor_model_parameters("rad")) parameters.push_back(std::move(doc));
  registry.add({"encoder_input", "hwio", "Incremental encoder: quantised angle, delay samples late.",
                {{"angle", "1", "true angle (rad), offline", "rad"}},
                {{"out", "1", "measured angle (rad)", "rad"}},
                parameters,
                "raw = floor(sign (angle + b + w - offset) / q + noise n), out = sign (raw[k - delay] + c) q + offset, "
                "q = 2 pi / (counts_per_revolution gear_ratio), c = 0 (floor: mean -q/2) or 1/2 (centre: true); "
                "b: bias, w: white noise (see rate_gyro_input)"},
               [](const BlockParameters& p) {
                 const SensorModel model = read_sensor_model(p);
                 return std::make_unique<EncoderInput>(p.number("counts_per_revolution"), p.number("gear_ratio", 1.0),
                                                       p.integer("sign", 1), p.number("offset", 0.0),
                                                       p.number("period"), p.number("noise", 0.0),
                                                       static_cast<std::uint64_t>(p.integer("seed", 1)), placement_of(p), model,
                                                       p.boolean("centre", false));
               });
}

}  // namespace rigflow::hwio
