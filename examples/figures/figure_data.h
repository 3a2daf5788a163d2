// Reading what the rigflow commands write, for the figure programs: CSV files with a header
// and text or number cells (run results, sweep results with their status column, the trim
// sweep, the Nyquist CSV of `rigflow analyze`), and numbers out of `rigflow analyze --json`.
#pragma once

#include <string>
#include <vector>

namespace rigflow::figures {

struct Table {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  // Throws UserError naming the file if there is no such column.
  int column(const std::string& name) const;
  // The column as numbers (UserError for a cell that is not a number).
  std::vector<double> numbers(const std::string& name) const;
  std::vector<std::string> texts(const std::string& name) const;
};

// Lines starting with '#' and empty lines are skipped; the first other line is the header.
Table read_table(const std::string& path);

// The numbers of `"key": value` or `"key": [v, ...]` in a JSON text (nested arrays flattened).
// Throws UserError if the key is absent.
std::vector<double> json_numbers(const std::string& json_path, const std::string& key);

}  // namespace rigflow::figures
