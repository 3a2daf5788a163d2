#include "examples/figures/figure_data.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "framework/error.h"

namespace rigflow::figures {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double to_number(const std::string& text, const std::string& where) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) throw UserError(where + ": not a number: '" + text + "'");
  return value;
}

}  // namespace

int Table::column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  throw UserError(path + ": no column '" + name + "'");
}

std::vector<std::string> Table::texts(const std::string& name) const {
  const int c = column(name);
  std::vector<std::string> out;
  for (const auto& row : rows) out.push_back(c < static_cast<int>(row.size()) ? row[c] : "");
  return out;
}

std::vector<double> Table::numbers(const std::string& name) const {
  std::vector<double> out;
  for (const std::string& text : texts(name)) out.push_back(to_number(text, path + ": column " + name));
  return out;
}

Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UserError("cannot read " + path);
  Table table;
  table.path = path;
  std::string line;
  bool have_header = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!have_header) {
      table.header = split(line);
      have_header = true;
    } else {
      table.rows.push_back(split(line));
    }
  }
  if (!have_header) throw UserError(path + ": no header line");
  return table;
}

std::vector<double> json_numbers(const std::string& json_path, const std::string& key) {
  std::ifstream in(json_path);
  if (!in) throw UserError("cannot read " + json_path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string json = text.str();
  const std::string quoted = "\"" + key + "\"";
  size_t at = json.find(quoted);
  if (at == std::string::npos) throw UserError(json_path + ": no key '" + key + "'");
  at = json.find(':', at + quoted.size()) + 1;
  std::vector<double> values;
  int depth = 0;
  while (at < json.size()) {
    const char c = json[at];
    if (c == '[') {
      ++depth, ++at;
    } else if (c == ']') {
      if (--depth <= 0) break;
      ++at;
    } else if (c == ',' || c == ' ' || c == '\n') {
      if (depth == 0 && c == ',') break;
      ++at;
    } else {
      char* end = nullptr;
      values.push_back(std::strtod(json.c_str() + at, &end));
      if (end == json.c_str() + at) throw UserError(json_path + ": '" + key + "' is not numeric");
      at = end - json.c_str();
      if (depth == 0) break;
    }
  }
  return values;
}

}  // namespace rigflow::figures
