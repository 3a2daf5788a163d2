#include "framework/jacobian_check.h"

#include <algorithm>
#include <cmath>
#include <optional>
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

// One block's outputs and derivatives, evaluated alone on the workspace's current signals. An
// input wired from the block's own output (a self-loop) is put back to its value before the
// derivatives are computed: a perturbation reaching it through the wire is not the block's own
// dependence.
struct BlockProbe {
  const Block& block;
  Context context;
  const std::vector<int>& output_signals;
  const std::vector<std::pair<int, double>>& pinned;  // signal, value
  double* frame_signals;
  std::vector<double> outputs, derivatives;

  void evaluate() {
    block.calc_outputs(context);
    outputs.resize(output_signals.size());
    for (size_t r = 0; r < output_signals.size(); ++r) outputs[r] = frame_signals[output_signals[r]];
    for (const auto& [signal, value] : pinned) frame_signals[signal] = value;
    block.calc_derivatives(context);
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
    std::vector<std::pair<int, double>> pinned;
    for (int u : input_signals)
      if (std::count(output_signals.begin(), output_signals.end(), u)) pinned.emplace_back(u, ws.signals[u]);
    BlockProbe base{block, Context(&ws.frame, &layout), output_signals, pinned, ws.frame.signals, {}, {}};
    base.evaluate();
    const auto report = [&](const std::string& row, const std::string& column, double value) {
      std::ostringstream text;
      text << "block '" << block.name() << "' (" << block.type_name() << "): d(" << row << ")/d(" << column
           << ") = " << value << " is missing from its declared Jacobian pattern";
      problems.push_back(text.str());
    };
    // Perturbs `value` (a state or an input signal), re-evaluates the block alone and reports
    // every entry that moved but is declared for none of `columns` (the input elements that read
    // one signal: two ports may be wired from the same output).
    const auto probe = [&](double& value, const std::vector<int>& columns, const std::string& column_name,
                           const std::set<std::pair<int, int>>& on_outputs,
                           const std::set<std::pair<int, int>>& on_derivatives) {
      const double saved = value, h = increment_for(saved);
      value = saved + h;
      BlockProbe perturbed{block, Context(&ws.frame, &layout), output_signals, pinned, ws.frame.signals, {}, {}};
      perturbed.evaluate();
      value = saved;
      const auto declared_for = [&](const std::set<std::pair<int, int>>& entries, int row) {
        for (int column : columns)
          if (entries.count({row, column})) return true;
        return false;
      };
      for (size_t r = 0; r < output_signals.size(); ++r)
        if (moved(base.outputs[r], perturbed.outputs[r]) && !declared_for(on_outputs, static_cast<int>(r)))
          report(element_name(block.outputs(), static_cast<int>(r)), column_name,
                 (perturbed.outputs[r] - base.outputs[r]) / h);
      for (int r = 0; r < block.num_states(); ++r)
        if (moved(base.derivatives[r], perturbed.derivatives[r]) && !declared_for(on_derivatives, r))
          report("d " + state_name(block, r) + "/dt", column_name, (perturbed.derivatives[r] - base.derivatives[r]) / h);
    };
    for (int x = 0; x < block.num_states(); ++x)
      probe(ws.states[layout.state_offset + x], {x}, state_name(block, x), output_state, derivative_state);
    std::set<int> probed;
    for (int u = 0; u < static_cast<int>(input_signals.size()); ++u) {
      const int signal = input_signals[u];
      // An input wired from this block's own output would be overwritten by evaluating it.
      if (std::count(output_signals.begin(), output_signals.end(), signal) || !probed.insert(signal).second) continue;
      std::vector<int> readers;
      for (int v = 0; v < static_cast<int>(input_signals.size()); ++v)
        if (input_signals[v] == signal) readers.push_back(v);
      probe(ws.signals[signal], readers, element_name(block.inputs(), u), output_input, derivative_input);
    }
    ws.signals = signals;  // same sizes: copies, no reallocation
    ws.states = states;
    ws.derivatives = derivatives;
  }
  return problems;
}

std::vector<std::string> check_block_analytic_jacobians(const CompiledDiagram& compiled, Workspace& ws, double t,
                                                        double tolerance) {
  std::vector<std::string> problems;
  const Diagram& diagram = compiled.diagram();
  compiled.calc_derivatives(ws, t);
  const Eigen::VectorXd signals = ws.signals, states = ws.states, derivatives = ws.derivatives;
  for (int b = 0; b < diagram.num_blocks(); ++b) {
    const Block& block = diagram.block(b);
    if (compiled.replaced(b) || compiled.rate_of(b) >= 0 || !block.has_analytic_jacobian()) continue;
    const std::optional<BlockJacobianPattern> declared = block.jacobian_pattern();
    if (!declared) {
      problems.push_back("block '" + block.name() + "' (" + block.type_name() +
                         ") says it knows its Jacobian but declares no pattern");
      continue;
    }
    const BlockLayout& layout = compiled.layout(b);
    std::vector<int> output_signals, input_signals;
    for (size_t p = 0; p < block.outputs().size(); ++p)
      for (int e = 0; e < block.outputs()[p].width; ++e) output_signals.push_back(layout.output_offsets[p] + e);
    for (size_t p = 0; p < block.inputs().size(); ++p)
      for (int e = 0; e < block.inputs()[p].width; ++e) input_signals.push_back(layout.input_offsets[p] + e);
    std::vector<std::pair<int, double>> pinned;
    for (int u : input_signals)
      if (std::count(output_signals.begin(), output_signals.end(), u)) pinned.emplace_back(u, ws.signals[u]);
    const BlockJacobianPattern& p = *declared;
    std::vector<double> values(p.output_state.size() + p.output_input.size() + p.derivative_state.size() +
                               p.derivative_input.size());
    double* at = values.data();
    BlockJacobianValues out{at, at + p.output_state.size(), at + p.output_state.size() + p.output_input.size(),
                            at + p.output_state.size() + p.output_input.size() + p.derivative_state.size()};
    BlockProbe base{block, Context(&ws.frame, &layout), output_signals, pinned, ws.frame.signals, {}, {}};
    base.evaluate();
    block.calc_jacobian(Context(&ws.frame, &layout), out);
    // Compares list `entries` (values at `given`) with the differences of perturbing each column.
    const auto compare = [&](const std::vector<std::pair<int, int>>& entries, const double* given, bool on_state,
                             bool rows_are_outputs) {
      for (size_t k = 0; k < entries.size(); ++k) {
        const auto [row, column] = entries[k];
        double& value = on_state ? ws.states[layout.state_offset + column] : ws.signals[input_signals[column]];
        if (!on_state && std::count(output_signals.begin(), output_signals.end(), input_signals[column])) continue;
        const double saved = value, h = increment_for(saved);
        value = saved + h;
        BlockProbe perturbed{block, Context(&ws.frame, &layout), output_signals, pinned, ws.frame.signals, {}, {}};
        perturbed.evaluate();
        value = saved;
        const double difference = rows_are_outputs ? (perturbed.outputs[row] - base.outputs[row]) / h
                                                   : (perturbed.derivatives[row] - base.derivatives[row]) / h;
        if (std::abs(difference - given[k]) > tolerance * (1.0 + std::abs(given[k]))) {
          std::ostringstream text;
          text << "block '" << block.name() << "' (" << block.type_name() << "): d("
               << (rows_are_outputs ? element_name(block.outputs(), row) : "d " + state_name(block, row) + "/dt")
               << ")/d(" << (on_state ? state_name(block, column) : element_name(block.inputs(), column))
               << ") is " << given[k] << " by calc_jacobian but " << difference << " by finite differences";
          problems.push_back(text.str());
        }
      }
    };
    compare(p.output_state, out.output_state, true, true);
    compare(p.output_input, out.output_input, false, true);
    compare(p.derivative_state, out.derivative_state, true, false);
    compare(p.derivative_input, out.derivative_input, false, false);
    ws.signals = signals;
    ws.states = states;
    ws.derivatives = derivatives;
  }
  return problems;
}

}  // namespace rigflow
