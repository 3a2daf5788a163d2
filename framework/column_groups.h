// Column grouping for finite-difference Jacobians (Curtis, Powell and Reid, 1974): columns that
// share no row can be perturbed together, so one right-hand-side evaluation fills all of them.
// The groups are a greedy colouring of the column intersection graph.
#pragma once

#include <vector>

#include "framework/jacobian_pattern.h"

namespace rigflow {

// Groups of columns, no two in a group with a row in common; every column in exactly one group.
// Greedy, in column order: each column takes the first group none of its neighbours is in. A
// chain's bidiagonal pattern gets 2 groups, a dense one `size`.
std::vector<std::vector<int>> group_columns(const JacobianPattern& pattern);
// The same for a rectangular matrix given by its columns: rows_of_column[j] holds the rows of
// column j, each below `rows`.
std::vector<std::vector<int>> group_columns(const std::vector<std::vector<int>>& rows_of_column, int rows);

}  // namespace rigflow
