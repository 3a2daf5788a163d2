// Names the first signal of a workspace that is not finite, for solver error messages.
#pragma once

#include <string>

#include "framework/compiled_diagram.h"

namespace rigflow {

// "block.port[i] became nan" (or inf, -inf) for the first output, in evaluation order, that is
// not finite; "" when every output is finite.
std::string non_finite_signal(const CompiledDiagram& compiled, const Workspace& ws);

}  // namespace rigflow
