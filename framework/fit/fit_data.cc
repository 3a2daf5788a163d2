#include "framework/fit/fit_data.h"

#include <cmath>
#include <fstream>

#include "framework/column_file.h"
#include "framework/error.h"

namespace rigflow::fit {

int FitData::column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

int FitData::required_column(const std::string& name, const std::string& needed_for) const {
  const int found = column(name);
  if (found < 0)
    throw UserError(SourceLocation{path, header_line, 1},
                    "the log has no column '" + name + "', which the fit needs for " + needed_for);
  return found;
}

namespace {

// The `# key: value` lines before the header, as rigflow rt writes them.
void read_meta(const std::string& path, FitData& data) {
  std::ifstream in(path);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] != '#') break;
    const auto colon = line.find(": ");
    if (line.rfind("# ", 0) != 0 || colon == std::string::npos) continue;  // a plain comment
    data.meta[line.substr(2, colon - 2)] = line.substr(colon + 2);
    data.meta_lines[line.substr(2, colon - 2)] = number;
  }
}

}  // namespace

FitData read_fit_data(const std::string& path) {
  FitData data;
  data.path = path;
  const SourceLocation named{path, 0, 0};
  const CsvLine header = read_csv_rows_with_header(
      path,
      [&](const CsvLine& row) {
        if (data.columns.empty()) data.columns.resize(row.cells.size());
        const int r = static_cast<int>(data.lines.size());
        for (std::size_t c = 0; c < row.cells.size(); ++c) {
          const double value = parse_csv_number(row.cells[c], SourceLocation{path, row.line, row.columns[c]});
          if (!std::isfinite(value)) data.non_finite.push_back({r, static_cast<int>(c), row.line, row.columns[c]});
          data.columns[c].push_back(value);
        }
        data.lines.push_back(row.line);
      },
      named);
  data.names = header.cells;
  data.header_line = header.line;
  if (data.columns.empty()) data.columns.resize(data.names.size());
  read_meta(path, data);
  if (data.lines.empty()) throw UserError(SourceLocation{path, header.line, 1}, "the log has no rows");
  const int t = data.required_column("t", "the time of each row");
  data.time = data.columns[t];
  check_finite(data, {t});
  for (std::size_t r = 1; r < data.time.size(); ++r)
    if (!(data.time[r] > data.time[r - 1]))
      throw UserError(SourceLocation{path, data.lines[r], 1}, "the time 't' does not increase from the row before");
  return data;
}

void check_finite(const FitData& data, const std::vector<int>& columns) {
  std::vector<const FitData::Bad*> bad;
  int last_row = -1;
  for (const auto& cell : data.non_finite) {
    bool used = false;
    for (const int c : columns) used = used || c == cell.column;
    if (!used || cell.row == last_row) continue;
    bad.push_back(&cell);
    last_row = cell.row;
  }
  if (bad.empty()) return;
  std::string lines;
  for (std::size_t i = 0; i < bad.size() && i < 20; ++i) lines += (i ? ", " : "") + std::to_string(bad[i]->line);
  if (bad.size() > 20) lines += ", ... (" + std::to_string(bad.size()) + " rows)";
  const auto& first = *bad.front();
  throw UserError(SourceLocation{data.path, first.line, first.file_column},
                  "non-finite value in column '" + data.names[first.column] +
                      "'; the fit refuses rows with NaN or infinite values, here at line" +
                      (bad.size() > 1 ? "s " : " ") + lines);
}

}  // namespace rigflow::fit
