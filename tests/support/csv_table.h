// Reading a CSV of numbers in tests: optional '#' comment lines, a header, rows of numbers.
#pragma once

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace rigflow::testing {

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  // The index of a column, or -1 when there is none.
  int column(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

inline Csv read_csv(const std::string& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind("#", 0) == 0) {
  }
  if (line.empty()) return csv;
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::strtod(cell.c_str(), nullptr));
    csv.rows.push_back(row);
  }
  return csv;
}

}  // namespace rigflow::testing
