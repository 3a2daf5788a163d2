// The standard block library. register_standard_blocks adds every block type in blocks/ to a
// registry; a program with its own block types adds them to the same registry afterwards.
#pragma once

#include "framework/registry.h"

namespace rigflow {

void register_standard_blocks(BlockRegistry& registry);

// A registry holding the standard blocks (built once, then shared read-only).
const BlockRegistry& standard_registry();

}  // namespace rigflow
