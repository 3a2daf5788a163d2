#include "hwio/register.h"

#include "blocks/standard_blocks.h"
#include "hwio/analog_input.h"
#include "hwio/enable_input.h"
#include "hwio/encoder_input.h"
#include "hwio/motor_voltage_output.h"
#include "hwio/pulse_output.h"
#include "hwio/rate_gyro_input.h"

namespace rigflow::hwio {

void register_hwio_blocks(BlockRegistry& registry) {
  register_encoder_input(registry);
  register_rate_gyro_input(registry);
  register_motor_voltage_output(registry);
  register_analog_input(registry);
  register_esc_output(registry);
  register_steering_output(registry);
  register_enable_input(registry);
}

const BlockRegistry& standard_and_hwio_registry() {
  static const BlockRegistry registry = [] {
    BlockRegistry r;
    register_standard_blocks(r);
    register_hwio_blocks(r);
    return r;
  }();
  return registry;
}

}  // namespace rigflow::hwio
