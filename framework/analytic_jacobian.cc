#include "framework/analytic_jacobian.h"

#include <algorithm>
#include <stdexcept>

namespace rigflow {

namespace analytic_jacobian_cc {  // named: the framework is compiled in unity batches

bool has_entries(const BlockJacobianPattern& p) {
  return !p.output_state.empty() || !p.output_input.empty() || !p.derivative_state.empty() ||
         !p.derivative_input.empty();
}

std::vector<int> port_signals(const std::vector<PortDeclaration>& ports, const int* offsets) {
  std::vector<int> signals;
  for (size_t p = 0; p < ports.size(); ++p)
    for (int e = 0; e < ports[p].width; ++e) signals.push_back(offsets[p] + e);
  return signals;
}

}  // namespace analytic_jacobian_cc
using namespace analytic_jacobian_cc;

bool AnalyticJacobian::available(const CompiledDiagram& compiled) {
  const Diagram& diagram = compiled.diagram();
  for (int b = 0; b < diagram.num_blocks(); ++b) {
    const Block& block = diagram.block(b);
    if (compiled.replaced(b) || (compiled.rate_of(b) >= 0 && block.num_states() == 0)) continue;
    const BlockJacobianPattern effective = effective_jacobian_pattern(block);
    if (!has_entries(effective)) continue;
    if (!block.has_analytic_jacobian()) return false;
    const std::optional<BlockJacobianPattern> declared = block.jacobian_pattern();
    if (!declared || declared->output_input.size() != effective.output_input.size()) return false;
  }
  return true;
}

AnalyticJacobian::AnalyticJacobian(const CompiledDiagram& compiled, const JacobianPattern& storage)
    : compiled_(compiled) {
  if (!available(compiled)) throw std::invalid_argument("a block in the diagram does not know its Jacobian");
  const Diagram& diagram = compiled.diagram();
  const int states = compiled.num_states();
  int values = 0;
  const auto entries = [&](const std::vector<std::pair<int, int>>& list, int rows, int column_offset,
                           const std::vector<int>* column_signals) {
    Entries e;
    e.row_starts.assign(static_cast<size_t>(rows) + 1, 0);
    for (const auto& [r, c] : list) ++e.row_starts[r + 1];
    for (int r = 0; r < rows; ++r) e.row_starts[r + 1] += e.row_starts[r];
    e.order.resize(list.size());
    std::vector<int> next(e.row_starts.begin(), e.row_starts.end() - 1);
    for (size_t i = 0; i < list.size(); ++i) e.order[next[list[i].first]++] = static_cast<int>(i);
    for (const auto& [r, c] : list) e.columns.push_back(column_signals ? (*column_signals)[c] : column_offset + c);
    e.values_at = values;
    values += static_cast<int>(list.size());
    return e;
  };
  for (int b : compiled.evaluation_order()) {
    const Block& block = diagram.block(b);
    const bool continuous = compiled.rate_of(b) < 0;
    if (compiled.replaced(b) || (!continuous && block.num_states() == 0)) continue;
    const BlockJacobianPattern pattern = block.jacobian_pattern().value_or(BlockJacobianPattern{});
    const BlockLayout& layout = compiled.layout(b);
    BlockTerms terms{&block, &layout, continuous, port_signals(block.outputs(), layout.output_offsets), {}, {}, {}, {}};
    const std::vector<int> inputs = port_signals(block.inputs(), layout.input_offsets);
    const int rows = static_cast<int>(terms.output_signals.size()), offset = layout.state_offset;
    terms.output_state = entries(continuous ? pattern.output_state : decltype(pattern.output_state){}, rows, offset, nullptr);
    terms.output_input = entries(continuous ? pattern.output_input : decltype(pattern.output_input){}, rows, 0, &inputs);
    terms.derivative_state = entries(pattern.derivative_state, block.num_states(), offset, nullptr);
    terms.derivative_input = entries(pattern.derivative_input, block.num_states(), 0, &inputs);
    blocks_.push_back(std::move(terms));
  }
  values_.assign(static_cast<size_t>(values), 0.0);
  const std::vector<std::vector<int>> depends = signal_state_dependencies(compiled);
  signal_starts_.push_back(0);
  for (const auto& columns : depends) {
    signal_columns_.insert(signal_columns_.end(), columns.begin(), columns.end());
    signal_starts_.push_back(static_cast<int>(signal_columns_.size()));
  }
  signal_values_.assign(signal_columns_.size(), 0.0);
  // The storage by rows, each entry with its position in the compressed columns.
  row_starts_.assign(static_cast<size_t>(states) + 1, 0);
  for (int p = 0; p < storage.column_starts[states]; ++p) ++row_starts_[storage.row_indices[p] + 1];
  for (int i = 0; i < states; ++i) row_starts_[i + 1] += row_starts_[i];
  row_columns_.resize(storage.row_indices.size());
  row_positions_.resize(storage.row_indices.size());
  std::vector<int> next(row_starts_.begin(), row_starts_.end() - 1);
  for (int j = 0; j < states; ++j)
    for (int p = storage.column_starts[j]; p < storage.column_starts[j + 1]; ++p) {
      const int slot = next[storage.row_indices[p]]++;
      row_columns_[slot] = j;
      row_positions_[slot] = p;
    }
  storage_nonzeros_ = storage.nonzeros();
  accumulator_.assign(static_cast<size_t>(states), 0.0);
}

void AnalyticJacobian::accumulate(const Entries& on_state, const Entries& on_input, int row) {
  for (int k = on_state.row_starts[row]; k < on_state.row_starts[row + 1]; ++k) {
    const int i = on_state.order[k];
    accumulator_[on_state.columns[i]] += values_[on_state.values_at + i];
  }
  for (int k = on_input.row_starts[row]; k < on_input.row_starts[row + 1]; ++k) {
    const int i = on_input.order[k];
    const double weight = values_[on_input.values_at + i];
    const int signal = on_input.columns[i];
    for (int p = signal_starts_[signal]; p < signal_starts_[signal + 1]; ++p)
      accumulator_[signal_columns_[p]] += weight * signal_values_[p];
  }
}

void AnalyticJacobian::evaluate(Workspace& ws, double* values) {
  double* all = values_.data();
  for (const BlockTerms& t : blocks_) {
    BlockJacobianValues out{all + t.output_state.values_at, all + t.output_input.values_at,
                            all + t.derivative_state.values_at, all + t.derivative_input.values_at};
    t.block->calc_jacobian(Context(&ws.frame, t.layout), out);
  }
  for (const BlockTerms& t : blocks_) {
    if (!t.continuous) continue;
    for (size_t r = 0; r < t.output_signals.size(); ++r) {
      accumulate(t.output_state, t.output_input, static_cast<int>(r));
      const int s = t.output_signals[r];
      for (int p = signal_starts_[s]; p < signal_starts_[s + 1]; ++p) {
        signal_values_[p] = accumulator_[signal_columns_[p]];
        accumulator_[signal_columns_[p]] = 0.0;
      }
    }
  }
  std::fill(values, values + storage_nonzeros_, 0.0);
  for (const BlockTerms& t : blocks_) {
    for (int r = 0; r < t.block->num_states(); ++r) {
      accumulate(t.derivative_state, t.derivative_input, r);
      const int i = t.layout->state_offset + r;
      for (int p = row_starts_[i]; p < row_starts_[i + 1]; ++p) {
        values[row_positions_[p]] = accumulator_[row_columns_[p]];
        accumulator_[row_columns_[p]] = 0.0;
      }
    }
  }
}

}  // namespace rigflow
