// The one block registry of every rigflow command (issue 19): the standard blocks and the hwio
// blocks, exactly the types `rigflow blocks` lists. A diagram that `check` accepts is accepted by
// `run`, `linearize`, `trim`, `analyze`, `sweep`, `draw` and the rest alike; an hwio block models
// its sensor or actuator offline (hwio/hardware_block.h).
#pragma once

#include "framework/registry.h"

namespace rigflow::cli {

const BlockRegistry& command_registry();

}  // namespace rigflow::cli
