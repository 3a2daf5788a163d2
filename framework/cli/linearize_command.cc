// rigflow linearize FILE --block NAME [--at trim|initial] [--fix NAME=VALUE]... [--json]
// rigflow linearize FILE --input SIGNAL... --output SIGNAL... [--json]
//   [--discrete PERIOD [--method zoh|tustin|matched] [--prewarp W]]
// A, B, C, D by numerical differentiation about an operating point, and with --discrete also the
// model discretised at PERIOD (control::c2d). See docs/control.md.
#include <iomanip>
#include <iostream>
#include <memory>

#include "framework/cli/commands.h"
#include "framework/cli/operating_point.h"
#include "framework/cli/pole_report.h"
#include "framework/control/c2d.h"
#include "framework/control/linearize.h"
#include "framework/error.h"

namespace rigflow::cli {

namespace {

void print_matrix(const std::string& name, const Eigen::MatrixXd& M) {
  std::cout << name << " (" << M.rows() << "x" << M.cols() << "):\n";
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    std::cout << "  ";
    for (Eigen::Index c = 0; c < M.cols(); ++c) std::cout << std::setw(16) << M(r, c);
    std::cout << "\n";
  }
}

// "plant, filter" (every block that has continuous states), or "none".
std::string blocks_with_states(const CompiledDiagram& compiled) {
  std::string names;
  const Diagram& diagram = compiled.diagram();
  for (int b = 0; b < diagram.num_blocks(); ++b)
    if (diagram.block(b).num_states() > 0) names += (names.empty() ? "" : ", ") + diagram.block(b).name();
  return names.empty() ? "none" : names;
}

}  // namespace

Action add_linearize_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("linearize", "Linearise a block (or a diagram between named signals)");
  struct Options {
    std::string file, block, at;
    std::vector<std::string> fixes, inputs, outputs, overlays;
    bool json = false;
    double period = 0.0, prewarp = 0.0;
    std::string method = "zoh";
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("FILE", o->file, "diagram file")->required();
  cmd->add_option("--block", o->block, "the block to linearise");
  add_overlay_option(cmd, o->overlays);
  cmd->add_option("--at", o->at, "operating point: trim (with --fix) or initial; default trim if --fix is given")
      ->check(CLI::IsMember({"trim", "initial"}));
  cmd->add_option("--fix", o->fixes, "for --at trim: STATE=VALUE or INPUT=VALUE with units (repeatable)");
  cmd->add_option("--input", o->inputs, "whole diagram: signal where an input is added, block[.port[i]] (repeatable)");
  cmd->add_option("--output", o->outputs, "whole diagram: signal read, block.port[i] (repeatable)");
  cmd->add_flag("--json", o->json,
                "machine-readable result (keys A, B, C, D, x0, u0, y0, poles, damping, natural_frequency, "
                "time_constant, zeros, stability, verdict, unstable_poles; with --discrete also sample_period, method, "
                "Ad, Bd, Cd, Dd and the discrete_ pole keys)");
  auto* discrete = cmd->add_option("--discrete", o->period, "also print the model discretised at this period (s)");
  cmd->add_option("--method", o->method, "discretisation for --discrete: zoh (default), tustin, or matched (pole-zero; one input, one output)")
      ->check(CLI::IsMember({"zoh", "tustin", "matched"}))
      ->needs(discrete);
  cmd->add_option("--prewarp", o->prewarp, "Tustin only: frequency (rad/s) at which the response is kept exactly")
      ->needs(discrete);
  return [o, discrete]() {
    LoadedDiagram loaded = load_for_analysis(o->file, o->overlays);
    const CompiledDiagram& compiled = *loaded.compiled;
    control::LinearModel model;
    std::vector<std::string> state_names, input_names, output_names;
    std::string what;
    if (o->block.empty()) {
      if (o->inputs.empty() || o->outputs.empty())
        throw UsageError(std::string("linearize: ") + (o->inputs.empty() && o->outputs.empty() ? "nothing to linearise" :
                         o->inputs.empty() ? "--output needs --input" : "--input needs --output") +
                         ": give --block NAME (one block's model; blocks with states here: " +
                         blocks_with_states(compiled) +
                         "), or --input SIGNAL and --output SIGNAL (the whole diagram between them)");
      if (!o->fixes.empty() || o->at == "trim")
        throw UserError("linearize: --at trim and --fix apply to a single --block");
      Workspace ws = compiled.make_workspace();
      try {
        model = control::linearize_diagram(compiled, ws.states, o->inputs, o->outputs,
                                           compiled.diagram().simulation.t_start);
      } catch (const std::invalid_argument& e) {
        throw UserError(std::string("linearize: ") + e.what());
      }
      state_names = compiled.state_labels();
      input_names = o->inputs;
      output_names = o->outputs;
      what = "diagram '" + compiled.diagram().name + "' at its initial state";
    } else {
      if (!o->inputs.empty() || !o->outputs.empty())
        throw UserError("linearize: --input/--output are for the whole diagram; leave out --block");
      const int index = find_block(compiled, o->block);
      const Block& block = compiled.diagram().block(index);
      const bool at_trim = o->at == "trim" || (o->at.empty() && !o->fixes.empty());
      if (!at_trim && !o->fixes.empty()) throw UserError("linearize: --fix needs --at trim");
      Eigen::VectorXd x0 = compiled.diagram().initial_state(index), u0 = initial_inputs(compiled, index);
      if (at_trim) {
        const control::TrimResult trim = trim_in_diagram(compiled, index, parse_fixes(o->fixes, *loaded.scope));
        x0 = trim.x;
        u0 = trim.u;
      }
      model = control::linearize_block(block, x0, u0);
      state_names = block.state_names();
      input_names = input_labels(block);
      output_names = output_labels(block);
      what = "block '" + block.name() + "' at its " + (at_trim ? "trimmed equilibrium" : "initial state and inputs");
    }
    const bool discretise = discrete->count() > 0;  // --discrete 0 is an error, not "off"
    control::StateSpaceModel discrete_model;
    if (discretise) {
      if (o->prewarp != 0.0 && o->method != "tustin") throw UserError("linearize: --prewarp needs --method tustin");
      try {
        discrete_model = control::c2d({model.A, model.B, model.C, model.D}, o->period,
                                      control::parse_discretisation(o->method), o->prewarp);
      } catch (const std::invalid_argument& e) {
        throw UserError(std::string("linearize --discrete: ") + e.what());
      }
    }
    if (o->json) {
      std::cout << "{\"A\": " << json_matrix(model.A) << ", \"B\": " << json_matrix(model.B)
                << ", \"C\": " << json_matrix(model.C) << ", \"D\": " << json_matrix(model.D)
                << ", \"x0\": " << json_vector(model.x0) << ", \"u0\": " << json_vector(model.u0)
                << ", \"y0\": " << json_vector(model.y0) << ", \"state_names\": " << json_strings(state_names)
                << ", \"input_names\": " << json_strings(input_names)
                << ", \"output_names\": " << json_strings(output_names);
      if (discretise)
        std::cout << ", \"sample_period\": " << json_number(o->period) << ", \"method\": \"" << o->method
                  << "\", \"prewarp\": " << json_number(o->prewarp) << ", \"Ad\": " << json_matrix(discrete_model.A)
                  << ", \"Bd\": " << json_matrix(discrete_model.B) << ", \"Cd\": " << json_matrix(discrete_model.C)
                  << ", \"Dd\": " << json_matrix(discrete_model.D);
      std::cout << pole_report_json({model.A, model.B, model.C, model.D});
      if (discretise)
        std::cout << pole_report_json(
            {discrete_model.A, discrete_model.B, discrete_model.C, discrete_model.D, o->period}, "discrete_");
      std::cout << "}\n";
      return 0;
    }
    std::cout << "linearisation of " << what << "\n" << std::setprecision(8);
    std::cout << "states:";
    for (int i = 0; i < model.x0.size(); ++i) std::cout << " " << state_names[i] << "=" << model.x0[i];
    std::cout << "\ninputs:";
    for (int i = 0; i < model.u0.size(); ++i) std::cout << " " << input_names[i] << "=" << model.u0[i];
    std::cout << "\n";
    print_matrix("A", model.A);
    print_matrix("B", model.B);
    print_matrix("C", model.C);
    print_matrix("D", model.D);
    print_pole_report(std::cout, {model.A, model.B, model.C, model.D});
    if (discretise) {
      std::cout << "discrete model, sample period " << o->period << " s, "
                << (o->method == "zoh" ? std::string("zero-order hold") : o->method == "tustin" ? "Tustin" : "matched pole-zero")
                << (o->prewarp != 0.0 ? " prewarped at " + std::to_string(o->prewarp) + " rad/s" : std::string())
                << ": x[k+1] = Ad x[k] + Bd u[k], y[k] = Cd x[k] + Dd u[k]\n";
      print_matrix("Ad", discrete_model.A);
      print_matrix("Bd", discrete_model.B);
      print_matrix("Cd", discrete_model.C);
      print_matrix("Dd", discrete_model.D);
      print_pole_report(std::cout, {discrete_model.A, discrete_model.B, discrete_model.C, discrete_model.D, o->period});
    }
    return 0;
  };
}

}  // namespace rigflow::cli
