// rigflow schema [--kind diagram|rig|sweep]: the JSON Schema of a file kind, for editors
// (docs/yaml.md, "Editor support"); docs/schema/KIND.schema.json is this output.
#include <iostream>

#include "framework/cli/command_registry.h"
#include "framework/cli/commands.h"
#include "framework/cli/json_schema.h"

namespace rigflow::cli {

Action add_schema_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("schema", "Print the JSON Schema of a diagram, rig or sweep file, for editors (see docs/yaml.md)");
  auto kind = std::make_shared<std::string>("diagram");
  cmd->add_option("--kind", *kind, "the file kind")
      ->check(CLI::IsMember({"diagram", "rig", "sweep"}))
      ->capture_default_str();
  return [kind]() {
    const Json schema = *kind == "rig"     ? rig_schema()
                        : *kind == "sweep" ? sweep_schema()
                                           : diagram_schema(command_registry());
    std::cout << schema.dump() << "\n";
    return 0;
  };
}

}  // namespace rigflow::cli
