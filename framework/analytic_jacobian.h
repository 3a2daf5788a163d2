// df/dx of a compiled diagram assembled from the blocks' own Jacobians (Block::calc_jacobian)
// by the chain rule through the wires: each signal's sensitivity to the states is its block's
// output-state entries plus its output-input entries times the sensitivities of the signals
// it reads, in evaluation order; each derivative's row likewise. Sparse throughout: the rows
// and columns are those of the composed pattern (framework/jacobian_pattern.h).
#pragma once

#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/jacobian_pattern.h"

namespace rigflow {

class AnalyticJacobian {
 public:
  // Whether every block the Jacobian goes through knows its own: every continuous (and every
  // stateful) block that is not replaced and has any entry in its pattern, with a declaration
  // that keeps to its feedthrough (its values follow the declared lists).
  static bool available(const CompiledDiagram& compiled);

  // For `storage`: the diagram's pattern, possibly with entries added (the diagonal), which
  // evaluate() writes as zeros. Throws std::invalid_argument if available() is false.
  AnalyticJacobian(const CompiledDiagram& compiled, const JacobianPattern& storage);

  // df/dx at the workspace's frame (its states; outputs must be current there), into `values`
  // in storage's compressed-column order. Allocates nothing.
  void evaluate(Workspace& ws, double* values);

 private:
  struct Entries {  // one of a block's four lists, grouped by row
    std::vector<int> row_starts;  // entries of row r: order[row_starts[r] .. row_starts[r + 1])
    std::vector<int> order;       // indices into the block's list (and its values)
    std::vector<int> columns;     // per list entry: the state (global) or the input's signal
    int values_at = 0;            // where its values start in values_
  };
  struct BlockTerms {
    const Block* block;
    const BlockLayout* layout;
    bool continuous;  // its outputs move with the state (evaluation order), else they hold
    std::vector<int> output_signals;
    Entries output_state, output_input, derivative_state, derivative_input;
  };
  // Sums a row's entries into accumulator_: own states directly, inputs through their signals.
  void accumulate(const Entries& on_state, const Entries& on_input, int row);

  const CompiledDiagram& compiled_;
  std::vector<BlockTerms> blocks_;  // evaluation order
  std::vector<double> values_;      // every block's calc_jacobian output
  // The sensitivity of signal element s to the states: columns and values at
  // [signal_starts_[s], signal_starts_[s + 1]).
  std::vector<int> signal_starts_, signal_columns_;
  std::vector<double> signal_values_;
  // Row i of df/dx: its columns and their positions in the storage's value array.
  std::vector<int> row_starts_, row_columns_, row_positions_;
  long storage_nonzeros_ = 0;
  std::vector<double> accumulator_;  // one per state, zero between uses
};

}  // namespace rigflow
