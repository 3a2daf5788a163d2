// rigflow trim FILE --block NAME [--fix NAME=VALUE]... [--json]: an equilibrium of one block
// (dx/dt = 0) with some of its states and inputs fixed, solved by KINSOL. See docs/control.md.
// rigflow trim FILE --block BIKE --turn-radius R --speed V: a bicycle's optimal-posture steady
// turn instead (turn_trim.h, docs/bicycle.md).
#include <iomanip>
#include <iostream>
#include <memory>

#include "framework/cli/commands.h"
#include "framework/cli/operating_point.h"
#include "framework/cli/turn_trim.h"

namespace rigflow::cli {

Action add_trim_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("trim",
                                 "Find an equilibrium of a block with some states and inputs fixed, or a bicycle's "
                                 "optimal-posture steady turn (--turn-radius)");
  struct Options {
    std::string file, block;
    std::vector<std::string> fixes, overlays;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("FILE", o->file, "diagram file")->required();
  cmd->add_option("--block", o->block, "the block to trim")->required();
  auto* fix = cmd->add_option("--fix", o->fixes, "STATE=VALUE, INPUT=VALUE or INPUT[i]=VALUE, with units, e.g. theta2='-20 deg' (repeatable)");
  add_overlay_option(cmd, o->overlays);
  cmd->add_flag("--json", o->json, "machine-readable result");
  auto turn = std::make_shared<TurnTrimOptions>();
  auto* radius = cmd->add_option("--turn-radius", turn->radius,
                                 "steady turn of a bicycle block: radius of the rear contact's circle, m "
                                 "(positive turns right); paper 002 Fig. 2");
  radius->excludes(fix);
  cmd->add_option("--speed", turn->speed, "with --turn-radius: forward speed, m/s")->needs(radius);
  cmd->add_option("--wheel-rate", turn->wheel_rate, "with --turn-radius: rear wheel rate, rad/s (instead of --speed)")
      ->needs(radius);
  cmd->add_option("--lean-step", turn->lean_step_degrees, "with --turn-radius: step of the sign-change search, deg")
      ->default_val(0.5)
      ->needs(radius);
  auto* sweep = cmd->add_option("--sweep", turn->sweep_file,
                                "with --turn-radius: also write steer and torques against lean as CSV (Figs. 4-5)");
  sweep->needs(radius);
  cmd->add_option("--sweep-to", turn->sweep_to_degrees, "largest lean of the sweep, deg")->default_val(40)->needs(sweep);
  cmd->add_option("--sweep-step", turn->sweep_step_degrees, "lean step of the sweep, deg")->default_val(1)->needs(sweep);
  return [o, turn, radius]() {
    if (radius->count() > 0) {
      turn->file = o->file;
      turn->block = o->block;
      turn->json = o->json;
      return run_turn_trim(*turn);
    }
    LoadedDiagram loaded = load_for_analysis(o->file, o->overlays);
    const int index = find_block(*loaded.compiled, o->block);
    const Block& block = loaded.compiled->diagram().block(index);
    const control::TrimResult result = trim_in_diagram(*loaded.compiled, index, parse_fixes(o->fixes, *loaded.scope));
    const auto inputs = input_labels(block), outputs = output_labels(block);
    if (o->json) {
      std::cout << "{\"block\": " << json_string(block.name()) << ", \"state_names\": " << json_strings(block.state_names())
                << ", \"x\": " << json_vector(result.x) << ", \"input_names\": " << json_strings(inputs)
                << ", \"u\": " << json_vector(result.u) << ", \"output_names\": " << json_strings(outputs)
                << ", \"y\": " << json_vector(result.y) << ", \"residual\": " << json_number(result.residual)
                << ", \"iterations\": " << result.iterations << "}\n";
      return 0;
    }
    std::cout << "equilibrium of '" << block.name() << "' (KINSOL, " << result.iterations
              << " iterations, max |dx/dt| = " << result.residual << ")\n"
              << std::setprecision(10);
    std::cout << "  states:\n";
    for (int i = 0; i < result.x.size(); ++i) std::cout << "    " << block.state_names()[i] << " = " << result.x[i] << "\n";
    std::cout << "  inputs:\n";
    for (int i = 0; i < result.u.size(); ++i) std::cout << "    " << inputs[i] << " = " << result.u[i] << "\n";
    std::cout << "  outputs:\n";
    for (int i = 0; i < result.y.size(); ++i) std::cout << "    " << outputs[i] << " = " << result.y[i] << "\n";
    return 0;
  };
}

}  // namespace rigflow::cli
