// Registers the discrete blocks with a registry (called by register_standard_blocks).
#include "framework/registry.h"

namespace rigflow {

void register_discrete_blocks(BlockRegistry& registry) {
  (void)registry;  // no blocks in this group yet
}

}  // namespace rigflow
