// Registers the control blocks with a registry (called by register_standard_blocks).
#include "blocks/control/bumpless_transfer.h"
#include "blocks/control/dlqr.h"
#include "blocks/control/kalman_filter.h"
#include "blocks/control/lqr.h"
#include "blocks/control/luenberger_observer.h"
#include "blocks/control/pid.h"
#include "blocks/control/switch_supervisor.h"
#include "blocks/control/variable_state_feedback.h"
#include "framework/registry.h"

namespace rigflow {

void register_control_blocks(BlockRegistry& registry) {
  register_lqr(registry);
  register_dlqr(registry);
  register_luenberger_observer(registry);
  register_kalman_filter(registry);
  register_switch_supervisor(registry);
  register_bumpless_transfer(registry);
  register_pid(registry);
  register_variable_state_feedback(registry);
}

}  // namespace rigflow
