// Registers the signal routing blocks with a registry (called by register_standard_blocks).
#include "blocks/routing/multiport_switch.h"
#include "blocks/routing/switch.h"
#include "framework/registry.h"

namespace rigflow {

void register_routing_blocks(BlockRegistry& registry) {
  register_switch(registry);
  register_multiport_switch(registry);
}

}  // namespace rigflow
