// Registers the hwio block types (sensor and actuator models offline, pass-through on the rig).
#pragma once

#include "framework/registry.h"

namespace rigflow::hwio {

void register_hwio_blocks(BlockRegistry& registry);
// The standard blocks and the hwio blocks (built once, then shared read-only).
const BlockRegistry& standard_and_hwio_registry();

}  // namespace rigflow::hwio

namespace rigflow {
using hwio::register_hwio_blocks;
}
