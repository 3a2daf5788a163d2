// Registers the plants blocks with a registry (called by register_standard_blocks).
#include "blocks/plants/tlip.h"
#include "blocks/plants/bicycle_linear.h"
#include "blocks/plants/bicycle_whipple.h"
#include "blocks/plants/bicycle_turn_lqr.h"
#include "framework/registry.h"

namespace rigflow {

void register_plant_blocks(BlockRegistry& registry) {
  register_bicycle_linear(registry);
  register_bicycle_whipple(registry);
  register_bicycle_turn_lqr(registry);
  register_tlip(registry);
}

}  // namespace rigflow
