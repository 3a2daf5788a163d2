#include "blocks/standard_blocks.h"

#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "blocks/math/sum.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/step.h"

namespace rigflow {

void register_standard_blocks(BlockRegistry& registry) {
  // sources
  register_constant(registry);
  register_step(registry);
  // math
  register_gain(registry);
  register_sum(registry);
  // continuous
  register_integrator(registry);
}

const BlockRegistry& standard_registry() {
  static const BlockRegistry registry = [] {
    BlockRegistry r;
    register_standard_blocks(r);
    return r;
  }();
  return registry;
}

}  // namespace rigflow
