#include "blocks/standard_blocks.h"

namespace rigflow {

// Each group of blocks registers itself in <group>/register.cc.
void register_source_blocks(BlockRegistry& registry);
void register_math_blocks(BlockRegistry& registry);
void register_logic_blocks(BlockRegistry& registry);
void register_routing_blocks(BlockRegistry& registry);
void register_continuous_blocks(BlockRegistry& registry);
void register_discrete_blocks(BlockRegistry& registry);
void register_filter_blocks(BlockRegistry& registry);  // filters/filters.cc
void register_control_blocks(BlockRegistry& registry);
void register_plant_blocks(BlockRegistry& registry);
void register_actuator_blocks(BlockRegistry& registry);
void register_sink_blocks(BlockRegistry& registry);

void register_standard_blocks(BlockRegistry& registry) {
  register_source_blocks(registry);
  register_math_blocks(registry);
  register_logic_blocks(registry);
  register_routing_blocks(registry);
  register_continuous_blocks(registry);
  register_discrete_blocks(registry);
  register_filter_blocks(registry);
  register_control_blocks(registry);
  register_plant_blocks(registry);
  register_actuator_blocks(registry);
  register_sink_blocks(registry);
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
