// Registers the discrete blocks with a registry (called by register_standard_blocks).
#include "blocks/discrete/discrete_state_space.h"
#include "blocks/discrete/discrete_transfer_function.h"
#include "blocks/discrete/unit_delay.h"
#include "blocks/discrete/zero_order_hold.h"
#include "framework/registry.h"

namespace rigflow {

void register_discrete_blocks(BlockRegistry& registry) {
  register_discrete_state_space(registry);
  register_unit_delay(registry);
  register_zero_order_hold(registry);
  register_discrete_transfer_function(registry);
}

}  // namespace rigflow
