// JSON Schemas (draft-07) of rigflow's three file kinds, printed by `rigflow schema` and kept in
// docs/schema/ for editors that speak the YAML language server (docs/yaml.md, "Editor support").
// The diagram schema is generated from a block registry; rig and sweep files have no registry,
// so their keys are described in file_schemas.cc, beside the readers' own lists.
//
// A schema may only refuse what rigflow refuses: where the loader accepts several forms (a
// number, "0.5 s", an expression; a list or a parameter's name), the schema accepts them all.
// Checks that need the diagram itself (units, widths, wiring) stay with `rigflow check`.
#pragma once

#include <string>

#include "framework/cli/json_value.h"
#include "framework/registry.h"

namespace rigflow::cli {

Json diagram_schema(const BlockRegistry& registry);
Json rig_schema();    // file_schemas.cc
Json sweep_schema();  // file_schemas.cc

// The value forms every file kind shares.
namespace schema {

// A number: YAML's own, or text the loader evaluates: "0.5 s", "-20deg", "2*pi*f", "tau".
Json quantity(const std::string& description);
// A quantity, or a list of them (a vector), or a parameter holding a list.
Json quantity_list(const std::string& description);
// A scalar read as text: YAML reads `name: 5` as a number, which rigflow takes as "5".
Json text(const std::string& description);
// The version key that starts a file: `rigflow: 1`, `rigflow_rig: 1` (1 or "1").
Json version(const std::string& description);
// block.port, block.port[i] or block.port[i:j]; `bare_allowed`: also a subsystem's own port.
std::string endpoint_pattern(bool bare_allowed);
// {"type": "object", "additionalProperties": false, "properties": {}}: only the keys set later.
Json closed_object(const std::string& description);
// A document with "$schema", "title" and "description" (which says how to regenerate it).
Json document(const std::string& title, const std::string& kind, const std::string& description);

}  // namespace schema
}  // namespace rigflow::cli
