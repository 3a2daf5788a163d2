// rigflow check FILE: loads, builds and compiles a diagram and prints a summary.
#include <iostream>

#include "blocks/standard_blocks.h"
#include "framework/cli/command_registry.h"
#include "framework/cli/commands.h"
#include "framework/compiled_diagram.h"
#include "framework/loader.h"

namespace rigflow::cli {

namespace {

// The signals whose unit is known, declared by their block or carried to it (docs/yaml.md).
void print_signal_units(const Diagram& d) {
  bool any = false;
  for (int b = 0; b < d.num_blocks(); ++b)
    for (size_t p = 0; p < d.block(b).outputs().size(); ++p) {
      const std::string units = units_text(d.output_units(b, static_cast<int>(p)));
      if (units.empty()) continue;
      std::cout << (any ? "" : "  units:\n") << "    " << d.block(b).name() << "." << d.block(b).outputs()[p].name
                << ": " << units << "\n";
      any = true;
    }
}

}  // namespace

Action add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Validate a diagram and print a summary");
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("FILE", *file, "diagram file")->required();
  cmd->add_flag("--json", *json, "machine-readable summary");
  return [file, json]() {
    LoadOptions load;
    load.errors_to_build = true;  // the file's mistakes all at once
    CompiledDiagram compiled(build_diagram(load_diagram_file(*file, load), command_registry()));
    const Diagram& d = compiled.diagram();
    if (*json) {
      std::cout << "{\"name\": " << json_string(d.name) << ", \"blocks\": " << d.num_blocks()
                << ", \"states\": " << compiled.num_states()
                << ", \"discrete_states\": " << compiled.num_discrete_states()
                << ", \"zero_crossings\": " << compiled.num_zero_crossings() << ", \"rates\": [";
      for (size_t r = 0; r < compiled.sample_times().size(); ++r)
        std::cout << (r ? ", " : "") << json_number(compiled.sample_times()[r].period);
      // Parallel to "rates" (a list of periods, as before), so that existing readers keep working.
      std::cout << "], \"rate_offsets\": [";
      for (size_t r = 0; r < compiled.sample_times().size(); ++r)
        std::cout << (r ? ", " : "") << json_number(compiled.sample_times()[r].offset);
      std::cout << "], \"signals\": " << compiled.num_signals() << "}\n";
      return 0;
    }
    std::cout << *file << ": ok\n"
              << "  diagram:        " << d.name << "\n"
              << "  blocks:         " << d.num_blocks() << "\n"
              << "  signals:        " << compiled.num_signals() << " values\n"
              << "  states:         " << compiled.num_states() << " continuous, " << compiled.num_discrete_states()
              << " discrete\n"
              << "  zero crossings: " << compiled.num_zero_crossings() << "\n"
              << "  rates:          continuous";
    for (const auto& rate : compiled.sample_times()) {
      std::cout << ", " << rate.period << " s";
      if (rate.offset != 0) std::cout << " (offset " << rate.offset << " s)";
    }
    std::cout << "\n  order:         ";
    for (int b : compiled.evaluation_order()) std::cout << " " << d.block(b).name();
    std::cout << "\n";
    print_signal_units(d);
    return 0;
  };
}

}  // namespace rigflow::cli
