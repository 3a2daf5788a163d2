#include "framework/cli/rt_log.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "framework/error.h"

namespace rigflow::cli {

std::vector<std::string> replay_preamble(const std::string& diagram, const std::string& rig, double period) {
  char exact[40];
  std::snprintf(exact, sizeof(exact), "%.17g", period);
  return {"rigflow-rt-log: 1", "diagram: " + std::filesystem::absolute(diagram).string(),
          "rig: " + std::filesystem::absolute(rig).string(), std::string("period: ") + exact};
}

int RtLog::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

RtLog read_rt_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UserError(SourceLocation{path, 0, 0}, "cannot open the log");
  RtLog log;
  log.path = path;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("# ", 0) == 0) {
      const auto colon = line.find(": ");
      if (colon == std::string::npos) throw UserError(SourceLocation{path, number, 3}, "a comment line is not 'key: value'");
      log.meta[line.substr(2, colon - 2)] = line.substr(colon + 2);
      continue;
    }
    if (log.header.empty()) {
      std::size_t start = 0;
      while (true) {
        const auto comma = line.find(',', start);
        log.header.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      continue;
    }
    if (log.rows.empty()) log.first_row_line = number;
    std::vector<double> row;
    row.reserve(log.header.size());
    const char* cursor = line.c_str();
    while (true) {
      char* end = nullptr;
      errno = 0;
      const double value = std::strtod(cursor, &end);
      if (end == cursor || (*end != ',' && *end != '\0'))
        throw UserError(SourceLocation{path, number, static_cast<int>(cursor - line.c_str()) + 1}, "not a number");
      row.push_back(value);
      if (*end == '\0') break;
      cursor = end + 1;
    }
    if (row.size() != log.header.size())
      throw UserError(SourceLocation{path, number, 1}, "the row has " + std::to_string(row.size()) +
                                                           " values but the header " +
                                                           std::to_string(log.header.size()) + " columns");
    log.rows.push_back(std::move(row));
  }
  if (log.header.empty()) throw UserError(SourceLocation{path, 1, 1}, "the log is empty");
  return log;
}

}  // namespace rigflow::cli
