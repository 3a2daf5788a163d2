// Registers the actuators blocks with a registry (called by register_standard_blocks).
#include "blocks/actuators/propeller_thrust.h"
#include "framework/registry.h"

namespace rigflow {

void register_actuator_blocks(BlockRegistry& registry) {
  register_propeller_thrust(registry);
}

}  // namespace rigflow
