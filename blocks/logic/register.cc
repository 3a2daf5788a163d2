// Registers the logic blocks with a registry (called by register_standard_blocks).
#include "blocks/logic/logic.h"
#include "blocks/logic/relational.h"
#include "framework/registry.h"

namespace rigflow {

void register_logic_blocks(BlockRegistry& registry) {
  register_relational(registry);
  register_logic(registry);
}

}  // namespace rigflow
