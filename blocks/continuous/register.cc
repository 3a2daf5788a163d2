// Registers the continuous blocks with a registry (called by register_standard_blocks).
#include "blocks/continuous/integrator.h"
#include "framework/registry.h"

namespace rigflow {

void register_continuous_blocks(BlockRegistry& registry) {
  register_integrator(registry);
}

}  // namespace rigflow
