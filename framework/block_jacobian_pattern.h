// What a block declares about its own Jacobian: which elements of its outputs and state
// derivatives depend on which elements of its continuous state and of its inputs. The compiled
// diagram composes these through the wires into the pattern of the whole system's df/dx
// (framework/jacobian_pattern.h). A block that declares nothing is taken as dense within itself,
// which is always correct, only slower.
#pragma once

#include <utility>
#include <vector>

namespace rigflow {

// Each list holds (row, column) pairs in the block's own element numbering: rows are output
// elements (all output ports one after another) or state derivatives, columns are state
// elements or input elements (all input ports one after another). Entries may repeat.
struct BlockJacobianPattern {
  std::vector<std::pair<int, int>> output_state;
  std::vector<std::pair<int, int>> output_input;
  std::vector<std::pair<int, int>> derivative_state;
  std::vector<std::pair<int, int>> derivative_input;
};

// Where a block writes its Jacobian's values (Block::calc_jacobian): one per entry of each list
// of its BlockJacobianPattern, in that order.
struct BlockJacobianValues {
  double* output_state = nullptr;
  double* output_input = nullptr;
  double* derivative_state = nullptr;
  double* derivative_input = nullptr;
};

// Appends (row0 + i, column0 + i) for i in [0, count): element i on element i.
inline void add_diagonal(std::vector<std::pair<int, int>>& entries, int count, int row0 = 0, int column0 = 0) {
  for (int i = 0; i < count; ++i) entries.emplace_back(row0 + i, column0 + i);
}

}  // namespace rigflow
