// What every hwio block shares. Offline a hwio block is a discrete sensor or actuator model:
// at each sample hit it converts the physical value to the raw integer the device would
// produce (range saturation, quantisation, optional seeded noise) and outputs the value
// converted back from the raw one sampled at the previous hit (a delay of one sample).
// On the rig (a diagram built with BuildOptions::on_rig, as `rigflow rt` and `rigflow replay`
// build theirs) the hardware already has those effects, so the block passes its input straight
// through, and declares that direct feedthrough: the schedule computes it after its source, in
// the same tick, whatever the order of the blocks in the file. The rig file binds the
// hardware's channels to the ports of the blocks it replaces (docs/rig.md).
//
// Sensor blocks (declare_sensor) model more of their sensor, in the unit of their port: white
// noise given as a density, an unknown bias that may drift as a random walk, and a delay of
// several samples (SensorModel; docs/rig.md, "Sensor models").
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "framework/registry.h"

namespace rigflow::hwio {

// Whether an hwio block models its device (offline) or stands for the real one (on the rig).
enum class Placement { kModel, kOnRig };
// The placement a diagram is being built for.
inline Placement placement_of(const BlockParameters& parameters) {
  return parameters.build_options().on_rig ? Placement::kOnRig : Placement::kModel;
}

inline constexpr int kMaxSensorDelay = 1000;

// A sensor's imperfections besides its device's resolution and range, in the port's unit.
struct SensorModel {
  double noise_density = 0.0;  // white noise, unit/sqrt(Hz): per-sample sigma = noise_density / sqrt(period)
  double bias = 0.0;           // the bias at the first sample, which the reader does not know
  double bias_drift = 0.0;     // random-walk bias, unit/s/sqrt(Hz): per-sample step sigma = bias_drift sqrt(period)
  int delay = 1;               // samples from taking a sample to outputting it, >= 1
};
// Reads noise_density, bias, bias_drift and delay; a bad value fails at its key.
SensorModel read_sensor_model(const BlockParameters& parameters);
// Their documentation, the bias in `unit` (a ParameterDoc dimension).
std::vector<ParameterDoc> sensor_model_parameters(const std::string& unit);

class HardwareBlock : public Block {
 public:
  bool on_rig() const { return on_rig_; }
  // Sensor blocks: the physical size of one count of their raw sample (0 for other blocks), so
  // that the emulator can check that a rig channel carries the same counts.
  virtual double physical_per_count() const { return 0.0; }
  bool is_sensor() const { return physical_per_count() > 0.0; }

 protected:
  explicit HardwareBlock(Placement placement) : on_rig_(placement == Placement::kOnRig) {}
  // Declares input `input_name`, output `output_name` (width 1; direct feedthrough on the rig
  // only), the sample period, and the discrete state [last raw sample, noise draw counter].
  void declare_channel(const std::string& input_name, const std::string& output_name, double period);
  // A sensor channel: the discrete state is [newest raw sample, draw counter, bias, older raw
  // samples...], delay raw samples in all.
  void declare_sensor(const std::string& input_name, const std::string& output_name, double period,
                      const SensorModel& model);
  // Standard normal draw number `counter` of the stream `seed` (counter-based: replayable).
  static double gaussian(std::uint64_t seed, std::uint64_t counter);
  // Offline: out = to_physical(previous raw). On the rig: out = in.
  template <typename ToPhysical>
  void output_channel(const Context& context, ToPhysical to_physical) const {
    context.output(0)[0] = on_rig_ ? context.input(0)[0] : to_physical(context.discrete_state()[0]);
  }
  // Offline: stores to_raw(in, noise) for the next hit, noise being a standard normal draw
  // when `seeded` (0 otherwise).
  template <typename ToRaw>
  void sample_channel(const Context& context, bool seeded, std::uint64_t seed, ToRaw to_raw) const {
    if (on_rig_) return;
    double* state = context.discrete_state();
    const double noise = seeded ? gaussian(seed, static_cast<std::uint64_t>(state[1])) : 0.0;
    state[0] = to_raw(context.input(0)[0], noise);
    state[1] += 1.0;
  }

  // Sensors, offline: out = to_physical(the raw sample taken `delay` hits ago). On the rig: out = in.
  template <typename ToPhysical>
  void output_sensor(const Context& context, ToPhysical to_physical) const {
    context.output(0)[0] = on_rig_ ? context.input(0)[0] : to_physical(context.discrete_state()[line(delay_ - 1)]);
  }
  // Sensors, offline: takes the raw sample to_raw(in + bias + white noise, n) into the delay
  // line, n being the standard normal draw for the block's own noise in counts (0 unless
  // `seeded`), then steps the bias's random walk. Three independent streams of one seed.
  template <typename ToRaw>
  void sample_sensor(const Context& context, bool seeded, std::uint64_t seed, ToRaw to_raw) const {
    if (on_rig_) return;
    double* state = context.discrete_state();
    const auto counter = static_cast<std::uint64_t>(state[1]);
    const double normal = seeded ? gaussian(seed, counter) : 0.0;
    const double white = white_sigma_ > 0 ? white_sigma_ * gaussian(stream(seed, 1), counter) : 0.0;
    for (int i = delay_ - 1; i > 0; --i) state[line(i)] = state[line(i - 1)];
    state[0] = to_raw(context.input(0)[0] + state[2] + white, normal);
    if (drift_step_ > 0) state[2] += drift_step_ * gaussian(stream(seed, 2), counter);
    state[1] += 1.0;
  }

 private:
  // The ports, the sample period and the initial discrete state every channel declares.
  void declare_ports(const std::string& input_name, const std::string& output_name, double period,
                     const Eigen::VectorXd& discrete_state);
  static int line(int age) { return age == 0 ? 0 : age + 2; }
  static std::uint64_t stream(std::uint64_t seed, std::uint64_t number) { return seed ^ (0xD1B54A32D192ED03ULL * number); }
  const bool on_rig_;
  int delay_ = 1;
  double white_sigma_ = 0.0, drift_step_ = 0.0;
};

}  // namespace rigflow::hwio
