// Registers the sinks blocks with a registry (called by register_standard_blocks).
#include "blocks/sinks/scope.h"
#include "framework/registry.h"

namespace rigflow {

void register_sink_blocks(BlockRegistry& registry) { register_scope(registry); }

}  // namespace rigflow
