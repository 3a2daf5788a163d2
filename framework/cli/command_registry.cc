#include "framework/cli/command_registry.h"

#include "hwio/register.h"

namespace rigflow::cli {

const BlockRegistry& command_registry() { return hwio::standard_and_hwio_registry(); }

}  // namespace rigflow::cli
