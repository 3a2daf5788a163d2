// The pictures of `rigflow run`: --plot FIG and the diagram's scope blocks, drawn after the
// run from the rows kept in memory (see docs/plot.md).
#pragma once

#include <string>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/diagram.h"
#include "framework/simulator.h"

namespace rigflow::cli {

// Adds what feeds each scope input to the logged signals (once each), so the scopes' signals
// are in the results. Returns true if the diagram has a scope.
bool log_scope_inputs(Diagram& diagram);

// Draws every scope of `compiled` into its file, relative to the folder of `results_path`,
// and, if `plot_path` is not empty, every logged port into it (one subplot per port).
// Returns the pictures written.
std::vector<std::string> draw_run_pictures(const CompiledDiagram& compiled, const Simulator& simulator, const ResultTable& table,
                       const std::string& results_path, const std::string& plot_path);

}  // namespace rigflow::cli
