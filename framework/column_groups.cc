#include "framework/column_groups.h"

namespace rigflow {

std::vector<std::vector<int>> group_columns(const JacobianPattern& pattern) {
  const int n = pattern.size;
  // Rows to columns (the pattern is stored by column).
  std::vector<std::vector<int>> columns_of_row(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j)
    for (int p = pattern.column_starts[j]; p < pattern.column_starts[j + 1]; ++p)
      columns_of_row[pattern.row_indices[p]].push_back(j);
  std::vector<int> group_of(static_cast<size_t>(n), -1);
  std::vector<int> taken_by;  // taken_by[g] == j: group g holds a neighbour of column j
  std::vector<std::vector<int>> groups;
  for (int j = 0; j < n; ++j) {
    for (int p = pattern.column_starts[j]; p < pattern.column_starts[j + 1]; ++p)
      for (int k : columns_of_row[pattern.row_indices[p]])
        if (group_of[k] >= 0) taken_by[group_of[k]] = j;
    int g = 0;
    while (g < static_cast<int>(groups.size()) && taken_by[g] == j) ++g;
    if (g == static_cast<int>(groups.size())) {
      groups.emplace_back();
      taken_by.push_back(-1);
    }
    groups[g].push_back(j);
    group_of[j] = g;
  }
  return groups;
}

}  // namespace rigflow
