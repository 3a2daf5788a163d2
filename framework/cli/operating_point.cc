#include "framework/cli/operating_point.h"

#include <stdexcept>

#include "blocks/standard_blocks.h"
#include "framework/cli/command_registry.h"
#include "framework/cli/commands.h"
#include "framework/error.h"
#include "framework/loader.h"
#include "framework/overlay.h"
#include "framework/values.h"

namespace rigflow::cli {

LoadedDiagram load_for_analysis(const std::string& file, const std::vector<std::string>& overlays) {
  DiagramSpec spec = load_diagram_with_overlays(file, overlays, {}, command_registry());
  LoadedDiagram loaded;
  loaded.scope = spec.scope ? spec.scope : std::make_shared<Scope>();
  loaded.compiled = std::make_unique<CompiledDiagram>(build_diagram(spec, command_registry()));
  return loaded;
}

int find_block(const CompiledDiagram& compiled, const std::string& name) {
  const Diagram& diagram = compiled.diagram();
  const int index = diagram.block_index(name);
  if (index >= 0) return index;
  std::vector<std::string> names;
  for (int b = 0; b < diagram.num_blocks(); ++b) names.push_back(diagram.block(b).name());
  throw UserError("--block: no block called '" + name + "' in " + diagram.file + did_you_mean(name, names));
}

Eigen::VectorXd initial_inputs(const CompiledDiagram& compiled, int block) {
  Workspace ws = compiled.make_workspace();
  const double t0 = compiled.diagram().simulation.t_start;
  std::vector<unsigned char> hits(compiled.sample_times().size(), 1);
  compiled.calc_outputs_at_hits(ws, t0, hits.data());
  compiled.settle_modes(ws, t0);
  compiled.calc_outputs(ws, t0);
  const Block& b = compiled.diagram().block(block);
  int total = 0;
  for (const auto& port : b.inputs()) total += port.width;
  Eigen::VectorXd u(total);
  for (int p = 0, k = 0; p < static_cast<int>(b.inputs().size()); ++p)
    for (int e = 0; e < b.inputs()[p].width; ++e) u[k++] = ws.signals[compiled.layout(block).input_offsets[p] + e];
  return u;
}

std::vector<std::pair<std::string, double>> parse_fixes(const std::vector<std::string>& fixes, const Scope& scope) {
  std::vector<std::pair<std::string, double>> parsed;
  for (const auto& text : fixes) {
    const size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
      throw UserError("--fix " + text + ": expected NAME=VALUE (a state name, an input port or port[i])");
    SourceLocation where;
    where.file = "--fix " + text;
    parsed.emplace_back(text.substr(0, eq), evaluate_scalar(text.substr(eq + 1), scope, where));
  }
  return parsed;
}

control::TrimResult trim_in_diagram(const CompiledDiagram& compiled, int block,
                                    const std::vector<std::pair<std::string, double>>& fixed) {
  const Block& b = compiled.diagram().block(block);
  try {
    return control::trim_block(b, fixed, compiled.diagram().initial_state(block), initial_inputs(compiled, block));
  } catch (const std::exception& e) {  // invalid_argument (the fixes) or runtime_error (no convergence)
    throw UserError(compiled.diagram().block_location(block), e.what());
  }
}

namespace {
std::vector<std::string> labels(const std::vector<PortDeclaration>& ports) {
  std::vector<std::string> result;
  for (const auto& port : ports)
    for (int e = 0; e < port.width; ++e)
      result.push_back(port.width == 1 ? port.name : port.name + "[" + std::to_string(e) + "]");
  return result;
}
}  // namespace

std::vector<std::string> input_labels(const Block& block) { return labels(block.inputs()); }
std::vector<std::string> output_labels(const Block& block) { return labels(block.outputs()); }

std::string json_vector(const Eigen::VectorXd& values) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < values.size(); ++i) text += (i ? ", " : "") + json_number(values[i]);
  return text + "]";
}

std::string json_matrix(const Eigen::MatrixXd& values) {
  std::string text = "[";
  for (Eigen::Index r = 0; r < values.rows(); ++r) text += (r ? ", " : "") + json_vector(values.row(r).transpose());
  return text + "]";
}

std::string json_strings(const std::vector<std::string>& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + json_string(values[i]);
  return text + "]";
}

}  // namespace rigflow::cli
