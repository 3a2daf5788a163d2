// The `simulation:` section of a diagram file (times and solver settings), read into a
// SimulationSpec. Each setting is read on its own: a mistake in one is added to the list and
// the others are still read, so that a file's mistakes are reported together.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "framework/diagram_spec.h"
#include "framework/error.h"
#include "framework/values.h"

namespace rigflow {

// Reads `node` (absent or null: the defaults stay) into `sim`, adding every mistake to `errors`.
void read_simulation_section(const YAML::Node& node, const std::string& file, const Scope& scope,
                             SimulationSpec& sim, ErrorList& errors);

}  // namespace rigflow
