// Loading diagram files: YAML text → DiagramSpec, with every error placed at FILE:LINE:COL.
#pragma once

#include <map>
#include <string>

#include "framework/diagram_spec.h"

namespace rigflow {

struct LoadOptions {
  // "block.param" → value text, applied as if written in the file (rigflow run --set).
  std::map<std::string, std::string> overrides;
};

// Reads and expands a diagram file. Throws UserError on any problem in it.
DiagramSpec load_diagram_file(const std::string& path, const LoadOptions& options = {});
// The same from text in memory; `file` names it in messages.
DiagramSpec load_diagram_text(const std::string& text, const std::string& file,
                              const LoadOptions& options = {});

}  // namespace rigflow
