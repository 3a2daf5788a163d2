#include "framework/jacobian_pattern.h"

#include <algorithm>

namespace rigflow {

double JacobianPattern::density() const {
  return size == 0 ? 0.0 : static_cast<double>(nonzeros()) / (static_cast<double>(size) * size);
}

bool JacobianPattern::contains(int row, int column) const {
  const auto first = row_indices.begin() + column_starts[column];
  const auto last = row_indices.begin() + column_starts[column + 1];
  return std::binary_search(first, last, row);
}

int JacobianPattern::lower_bandwidth() const {
  int width = 0;
  for (int j = 0; j < size; ++j)
    for (int p = column_starts[j]; p < column_starts[j + 1]; ++p) width = std::max(width, row_indices[p] - j);
  return width;
}

int JacobianPattern::upper_bandwidth() const {
  int width = 0;
  for (int j = 0; j < size; ++j)
    for (int p = column_starts[j]; p < column_starts[j + 1]; ++p) width = std::max(width, j - row_indices[p]);
  return width;
}

JacobianPattern JacobianPattern::with_diagonal() const {
  std::vector<std::vector<int>> columns(static_cast<size_t>(size));
  for (int j = 0; j < size; ++j) {
    columns[j].assign(row_indices.begin() + column_starts[j], row_indices.begin() + column_starts[j + 1]);
    if (!std::binary_search(columns[j].begin(), columns[j].end(), j))
      columns[j].insert(std::lower_bound(columns[j].begin(), columns[j].end(), j), j);
  }
  JacobianPattern result;
  result.size = size;
  for (const auto& column : columns) {
    result.row_indices.insert(result.row_indices.end(), column.begin(), column.end());
    result.column_starts.push_back(static_cast<int>(result.row_indices.size()));
  }
  return result;
}

JacobianPattern pattern_from_rows(int size, std::vector<std::vector<int>> rows) {
  std::vector<int> counts(static_cast<size_t>(size), 0);
  for (auto& row : rows) {
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    for (int column : row) ++counts[column];
  }
  JacobianPattern pattern;
  pattern.size = size;
  pattern.column_starts.assign(static_cast<size_t>(size) + 1, 0);
  for (int j = 0; j < size; ++j) pattern.column_starts[j + 1] = pattern.column_starts[j] + counts[j];
  pattern.row_indices.resize(static_cast<size_t>(pattern.column_starts[size]));
  std::vector<int> next(pattern.column_starts.begin(), pattern.column_starts.end() - 1);
  for (int i = 0; i < static_cast<int>(rows.size()); ++i)  // rows in increasing order: columns stay sorted
    for (int column : rows[i]) pattern.row_indices[next[column]++] = i;
  return pattern;
}

namespace jacobian_pattern_cc {  // named: the framework is compiled in unity batches

// For each element of a block's ports, the port it belongs to.
std::vector<int> port_of_element(const std::vector<PortDeclaration>& ports) {
  std::vector<int> owner;
  for (size_t p = 0; p < ports.size(); ++p) owner.insert(owner.end(), static_cast<size_t>(ports[p].width), static_cast<int>(p));
  return owner;
}

}  // namespace jacobian_pattern_cc
using namespace jacobian_pattern_cc;

BlockJacobianPattern effective_jacobian_pattern(const Block& block) {
  const std::vector<int> output_port = port_of_element(block.outputs());
  const std::vector<int> input_port = port_of_element(block.inputs());
  const int outputs = static_cast<int>(output_port.size()), inputs = static_cast<int>(input_port.size());
  const int states = block.num_states();
  if (std::optional<BlockJacobianPattern> declared = block.jacobian_pattern()) {
    auto& entries = declared->output_input;
    entries.erase(std::remove_if(entries.begin(), entries.end(),
                                 [&](const std::pair<int, int>& e) {
                                   return !block.has_direct_feedthrough(output_port[e.first], input_port[e.second]);
                                 }),
                  entries.end());
    return *declared;
  }
  BlockJacobianPattern dense;
  for (int r = 0; r < outputs; ++r) {
    for (int x = 0; x < states; ++x) dense.output_state.emplace_back(r, x);
    for (int u = 0; u < inputs; ++u)
      if (block.has_direct_feedthrough(output_port[r], input_port[u])) dense.output_input.emplace_back(r, u);
  }
  for (int r = 0; r < states; ++r) {
    for (int x = 0; x < states; ++x) dense.derivative_state.emplace_back(r, x);
    for (int u = 0; u < inputs; ++u) dense.derivative_input.emplace_back(r, u);
  }
  return dense;
}

namespace jacobian_pattern_cc {  // named: the framework is compiled in unity batches

// The signal-buffer index of every input (or output) element of block b.
std::vector<int> element_signals(const CompiledDiagram& compiled, int b, bool inputs) {
  const Block& block = compiled.diagram().block(b);
  const BlockLayout& layout = compiled.layout(b);
  const auto& ports = inputs ? block.inputs() : block.outputs();
  std::vector<int> signals;
  for (size_t p = 0; p < ports.size(); ++p) {
    const int offset = inputs ? layout.input_offsets[p] : layout.output_offsets[p];
    for (int e = 0; e < ports[p].width; ++e) signals.push_back(offset + e);
  }
  return signals;
}

// rows[r] gets the global states row r depends on: its own states through `on_state`, and the
// states behind each input element through `on_input`.
void gather(std::vector<std::vector<int>>& rows, const std::vector<std::pair<int, int>>& on_state,
            const std::vector<std::pair<int, int>>& on_input, int state_offset, const std::vector<int>& input_signals,
            const std::vector<std::vector<int>>& signal_states) {
  for (const auto& [r, x] : on_state) rows[r].push_back(state_offset + x);
  for (const auto& [r, u] : on_input) {
    const auto& behind = signal_states[input_signals[u]];
    rows[r].insert(rows[r].end(), behind.begin(), behind.end());
  }
}

void sort_unique(std::vector<int>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace jacobian_pattern_cc
using namespace jacobian_pattern_cc;

std::vector<std::vector<int>> signal_state_dependencies(const CompiledDiagram& compiled) {
  const Diagram& diagram = compiled.diagram();
  // Filled in evaluation order, so that every feedthrough input is known before the block
  // that reads it.
  std::vector<std::vector<int>> signal_states(static_cast<size_t>(compiled.num_signals()));
  for (int b : compiled.evaluation_order()) {
    if (compiled.replaced(b) || compiled.rate_of(b) >= 0) continue;
    const BlockJacobianPattern pattern = effective_jacobian_pattern(diagram.block(b));
    const std::vector<int> outputs = element_signals(compiled, b, false);
    std::vector<std::vector<int>> rows(outputs.size());
    gather(rows, pattern.output_state, pattern.output_input, compiled.state_offset(b),
           element_signals(compiled, b, true), signal_states);
    for (size_t r = 0; r < rows.size(); ++r) {
      sort_unique(rows[r]);
      signal_states[outputs[r]] = std::move(rows[r]);
    }
  }
  return signal_states;
}

JacobianPattern diagram_jacobian_pattern(const CompiledDiagram& compiled) {
  const Diagram& diagram = compiled.diagram();
  const std::vector<std::vector<int>> signal_states = signal_state_dependencies(compiled);
  // Derivatives are computed after every output, so each input is complete by now (a plant's
  // input may come from a controller later in the order).
  std::vector<std::vector<int>> derivative_rows(static_cast<size_t>(compiled.num_states()));
  for (int b = 0; b < diagram.num_blocks(); ++b) {
    const Block& block = diagram.block(b);
    if (compiled.replaced(b) || block.num_states() == 0) continue;
    const BlockJacobianPattern pattern = effective_jacobian_pattern(block);
    std::vector<std::vector<int>> rows(static_cast<size_t>(block.num_states()));
    gather(rows, pattern.derivative_state, pattern.derivative_input, compiled.state_offset(b),
           element_signals(compiled, b, true), signal_states);
    for (int r = 0; r < block.num_states(); ++r) derivative_rows[compiled.state_offset(b) + r] = std::move(rows[r]);
  }
  return pattern_from_rows(compiled.num_states(), std::move(derivative_rows));
}

}  // namespace rigflow
