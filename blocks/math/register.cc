// Registers the math blocks with a registry (called by register_standard_blocks).
#include "blocks/math/abs.h"
#include "blocks/math/backlash.h"
#include "blocks/math/dead_zone.h"
#include "blocks/math/demux.h"
#include "blocks/math/expression.h"
#include "blocks/math/friction.h"
#include "blocks/math/gain.h"
#include "blocks/math/lookup_table.h"
#include "blocks/math/min_max.h"
#include "blocks/math/mux.h"
#include "blocks/math/product.h"
#include "blocks/math/quantizer.h"
#include "blocks/math/rate_limiter.h"
#include "blocks/math/relay.h"
#include "blocks/math/saturation.h"
#include "blocks/math/selector.h"
#include "blocks/math/sign.h"
#include "blocks/math/sum.h"
#include "framework/registry.h"

namespace rigflow {

void register_math_blocks(BlockRegistry& registry) {
  register_gain(registry);
  register_sum(registry);
  register_product(registry);
  register_saturation(registry);
  register_dead_zone(registry);
  register_abs(registry);
  register_sign(registry);
  register_quantizer(registry);
  register_relay(registry);
  register_rate_limiter(registry);
  register_backlash(registry);
  register_friction(registry);
  register_min_max(registry);
  register_lookup_table(registry);
  register_mux(registry);
  register_demux(registry);
  register_selector(registry);
  register_expression(registry);
}

}  // namespace rigflow
