#include "framework/jacobian_check.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include "framework/jacobian_pattern.h"

namespace rigflow {

namespace jacobian_check_cc {  // named: the framework is compiled in unity batches

double increment_for(double value) { return 1e-7 * std::max(1.0, std::abs(value)); }

bool moved(double before, double after) {
  return std::abs(after - before) > kNonzeroThreshold * (1.0 + std::abs(before));
}

// "out[2]" for element 2 of a block's outputs (or inputs) counted over all its ports.
std::string element_name(const std::vector<PortDeclaration>& ports, int element) {
  for (const PortDeclaration& port : ports) {
    if (element < port.width) return port.name + "[" + std::to_string(element) + "]";
    element -= port.width;
  }
  return "?";
}

std::string state_name(const Block& block, int state) {
  const auto& names = block.state_names();
  return static_cast<size_t>(state) < names.size() && !names[state].empty() ? names[state]
                                                                            : "x[" + std::to_string(state) + "]";
}

// One block's outputs and derivatives, evaluated alone on the workspace's current signals.
struct BlockProbe {
  const Block& block;
  Context context;
  const std::vector<int>& output_signals;
  std::vector<double> outputs, derivatives;
  const double* frame_signals;

  void evaluate() {
    block.calc_outputs(context);
    block.calc_derivatives(context);
    outputs.resize(output_signals.size());
    for (size_t r = 0; r < output_signals.size(); ++r) outputs[r] = frame_signals[output_signals[r]];
    derivatives.assign(context.derivative(), context.derivative() + block.num_states());
  }
};

}  // namespace jacobian_check_cc
using namespace jacobian_check_cc;

Eigen::MatrixXd finite_difference_jacobian(const CompiledDiagram& compiled, Workspace& ws, double t) {
  const int n = compiled.num_states();
  Eigen::MatrixXd jacobian(n, n);
  compiled.calc_derivatives(ws, t);
  const Eigen::VectorXd base = ws.derivatives;
  for (int j = 0; j < n; ++j) {
    const double saved = ws.states[j];
    const double h = increment_for(saved);
    ws.states[j] = saved + h;
    compiled.calc_derivatives(ws, t);
    for (int i = 0; i < n; ++i) jacobian(i, j) = moved(base[i], ws.derivatives[i]) ? (ws.derivatives[i] - base[i]) / h : 0.0;
    ws.states[j] = saved;
  }
  compiled.calc_derivatives(ws, t);
  return jacobian;
}

std::vector<std::string> check_block_jacobian_patterns(const CompiledDiagram& compiled, Workspace& ws, double t) {
  std::vector<std::string> problems;
  const Diagram& diagram = compiled.diagram();
  compiled.calc_derivatives(ws, t);
  const Eigen::VectorXd signals = ws.signals, states = ws.states, derivatives = ws.derivatives;
  for (int b = 0; b < diagram.num_blocks(); ++b) {
    if (compiled.replaced(b) || compiled.rate_of(b) >= 0) continue;
    const Block& block = diagram.block(b);
    const BlockLayout& layout = compiled.layout(b);
    const BlockJacobianPattern declared = effective_jacobian_pattern(block);
    const std::set<std::pair<int, int>> output_state(declared.output_state.begin(), declared.output_state.end());
    const std::set<std::pair<int, int>> output_input(declared.output_input.begin(), declared.output_input.end());
    const std::set<std::pair<int, int>> derivative_state(declared.derivative_state.begin(),
                                                         declared.derivative_state.end());
    const std::set<std::pair<int, int>> derivative_input(declared.derivative_input.begin(),
                                                         declared.derivative_input.end());
    std::vector<int> output_signals, input_signals;
    for (size_t p = 0; p < block.outputs().size(); ++p)
      for (int e = 0; e < block.outputs()[p].width; ++e) output_signals.push_back(layout.output_offsets[p] + e);
    for (size_t p = 0; p < block.inputs().size(); ++p)
      for (int e = 0; e < block.inputs()[p].width; ++e) input_signals.push_back(layout.input_offsets[p] + e);
    BlockProbe base{block, Context(&ws.frame, &layout), output_signals, {}, {}, ws.frame.signals};
    base.evaluate();
    const auto report = [&](const std::string& row, const std::string& column, double value) {
      std::ostringstream text;
      text << "block '" << block.name() << "' (" << block.type_name() << "): d(" << row << ")/d(" << column
           << ") = " << value << " is missing from its declared Jacobian pattern";
      problems.push_back(text.str());
    };
    // Perturbs `value` (a state or an input signal), re-evaluates the block alone and reports
    // every entry that moved but is not declared.
    const auto probe = [&](double& value, int column, const std::string& column_name,
                           const std::set<std::pair<int, int>>& on_outputs,
                           const std::set<std::pair<int, int>>& on_derivatives) {
      const double saved = value, h = increment_for(saved);
      value = saved + h;
      BlockProbe perturbed{block, Context(&ws.frame, &layout), output_signals, {}, {}, ws.frame.signals};
      perturbed.evaluate();
      value = saved;
      for (size_t r = 0; r < output_signals.size(); ++r)
        if (moved(base.outputs[r], perturbed.outputs[r]) && !on_outputs.count({static_cast<int>(r), column}))
          report(element_name(block.outputs(), static_cast<int>(r)), column_name,
                 (perturbed.outputs[r] - base.outputs[r]) / h);
      for (int r = 0; r < block.num_states(); ++r)
        if (moved(base.derivatives[r], perturbed.derivatives[r]) && !on_derivatives.count({r, column}))
          report("d " + state_name(block, r) + "/dt", column_name, (perturbed.derivatives[r] - base.derivatives[r]) / h);
    };
    for (int x = 0; x < block.num_states(); ++x)
      probe(ws.states[layout.state_offset + x], x, state_name(block, x), output_state, derivative_state);
    for (int u = 0; u < static_cast<int>(input_signals.size()); ++u) {
      // An input wired from this block's own output would be overwritten by evaluating it.
      if (std::count(output_signals.begin(), output_signals.end(), input_signals[u])) continue;
      probe(ws.signals[input_signals[u]], u, element_name(block.inputs(), u), output_input, derivative_input);
    }
    ws.signals = signals;  // same sizes: copies, no reallocation
    ws.states = states;
    ws.derivatives = derivatives;
  }
  return problems;
}

}  // namespace rigflow
