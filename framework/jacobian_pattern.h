// The structure of df/dx, the Jacobian of a compiled diagram's state derivatives with respect to
// its continuous states, composed from the blocks' own declarations (Block::jacobian_pattern)
// through the wires and the direct-feedthrough paths. It holds every entry that can be nonzero;
// the sparse and banded linear solvers and the column-grouped finite differences rely on that.
#pragma once

#include <vector>

#include "framework/block_jacobian_pattern.h"
#include "framework/compiled_diagram.h"

namespace rigflow {

// Compressed-column storage of a square pattern: column j's rows are
// row_indices[column_starts[j] .. column_starts[j + 1]), increasing.
struct JacobianPattern {
  int size = 0;
  std::vector<int> column_starts{0};
  std::vector<int> row_indices;

  long nonzeros() const { return static_cast<long>(row_indices.size()); }
  double density() const;  // nonzeros / size^2 (0 for size 0)
  bool contains(int row, int column) const;
  // The largest row - column below the diagonal and column - row above it (0 for a diagonal).
  int lower_bandwidth() const;
  int upper_bandwidth() const;
  // The same pattern with every diagonal entry present (the Newton matrix I - gamma J needs them).
  JacobianPattern with_diagonal() const;
};

// The pattern from lists of rows: rows[i] holds the columns of row i (any order, repeats allowed).
JacobianPattern pattern_from_rows(int size, std::vector<std::vector<int>> rows);

// A block's declaration, or the dense default (every output on every state and on the inputs it
// feeds through from; every derivative on every state and input). Output-input entries without
// declared direct feedthrough are dropped: the evaluation order does not honour them.
BlockJacobianPattern effective_jacobian_pattern(const Block& block);

// For every element of the signal buffer, the continuous states it depends on at the same
// instant (increasing): what the pattern below is composed from.
std::vector<std::vector<int>> signal_state_dependencies(const CompiledDiagram& compiled);

// The pattern of the whole diagram's df/dx. Discrete blocks' outputs hold between sample hits
// and replaced blocks' are written from outside, so neither depends on the continuous state.
JacobianPattern diagram_jacobian_pattern(const CompiledDiagram& compiled);

}  // namespace rigflow
