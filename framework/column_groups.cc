#include "framework/column_groups.h"

namespace rigflow {

std::vector<std::vector<int>> group_columns(const JacobianPattern& pattern) {
  std::vector<std::vector<int>> rows_of_column(static_cast<size_t>(pattern.size));
  for (int j = 0; j < pattern.size; ++j)
    rows_of_column[j].assign(pattern.row_indices.begin() + pattern.column_starts[j],
                             pattern.row_indices.begin() + pattern.column_starts[j + 1]);
  return group_columns(rows_of_column, pattern.size);
}

std::vector<std::vector<int>> group_columns(const std::vector<std::vector<int>>& rows_of_column, int rows) {
  const int n = static_cast<int>(rows_of_column.size());
  std::vector<std::vector<int>> columns_of_row(static_cast<size_t>(rows));
  for (int j = 0; j < n; ++j)
    for (int i : rows_of_column[j]) columns_of_row[i].push_back(j);
  std::vector<int> group_of(static_cast<size_t>(n), -1);
  std::vector<int> taken_by;  // taken_by[g] == j: group g holds a neighbour of column j
  std::vector<std::vector<int>> groups;
  for (int j = 0; j < n; ++j) {
    for (int i : rows_of_column[j])
      for (int k : columns_of_row[i])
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
