// Loading diagram files: YAML text → DiagramSpec, with every error placed at FILE:LINE:COL.
#pragma once

#include <map>
#include <string>

#include "framework/diagram_spec.h"

namespace rigflow {

struct LoadOptions {
  // "block.param" → value text, applied as if written in the file (rigflow run --set).
  std::map<std::string, std::string> overrides;
  // Keep going past a mistake that leaves the rest of the file readable (a bad block entry, wire,
  // log entry or simulation setting, an unknown key) and hand every one found to build_diagram
  // in DiagramSpec::errors, so that one run reports the file's mistakes together. Without it the
  // loader throws them all at its end. Only a caller that builds the spec should set it.
  bool errors_to_build = false;
};

// Reads and expands a diagram file. Throws UserError on any problem in it (all those found in
// one pass; see LoadOptions::errors_to_build).
DiagramSpec load_diagram_file(const std::string& path, const LoadOptions& options = {});
// The same from text in memory; `file` names it in messages.
DiagramSpec load_diagram_text(const std::string& text, const std::string& file,
                              const LoadOptions& options = {});

}  // namespace rigflow
