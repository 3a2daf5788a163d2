// Overlays: YAML files of `block.param: value` and `parameter: value` entries (what `rigflow
// fit --out` writes), applied to a diagram as if each entry were a `--set` (`--overlay FILE` on
// run, rt, analyze, trim and linearize). Later overlays win over earlier ones, `--set` over all.
// A key that names no block, no parameter of its block or no diagram parameter is a placed error
// in the overlay file.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "framework/diagram_spec.h"
#include "framework/error.h"
#include "framework/registry.h"

namespace rigflow {

struct OverlayEntry {
  std::string key, value;  // value: YAML text
  SourceLocation where;    // of the key
};

std::vector<OverlayEntry> read_overlay_file(const std::string& path);

// Loads the diagram with the overlays and then the `--set` overrides applied; every overlay
// key is checked against the diagram and the block types of `registry`. For build_diagram, which
// reports the file's mistakes (DiagramSpec::errors) with its own.
DiagramSpec load_diagram_with_overlays(const std::string& path, const std::vector<std::string>& overlays,
                                       const std::map<std::string, std::string>& sets, const BlockRegistry& registry);

}  // namespace rigflow
