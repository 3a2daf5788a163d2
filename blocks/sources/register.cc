// Registers the sources blocks with a registry (called by register_standard_blocks).
#include "blocks/sources/constant.h"
#include "blocks/sources/step.h"
#include "framework/registry.h"

namespace rigflow {

void register_source_blocks(BlockRegistry& registry) {
  register_constant(registry);
  register_step(registry);
}

}  // namespace rigflow
