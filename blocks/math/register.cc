// Registers the math blocks with a registry (called by register_standard_blocks).
#include "blocks/math/gain.h"
#include "blocks/math/sum.h"
#include "framework/registry.h"

namespace rigflow {

void register_math_blocks(BlockRegistry& registry) {
  register_gain(registry);
  register_sum(registry);
}

}  // namespace rigflow
