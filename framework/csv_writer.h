// Streams result rows to a CSV file as they are produced, so a run that fails part-way keeps
// everything up to the failure. Header: t,<block>.<port>[<i>],...
#pragma once

#include <fstream>
#include <string>

#include "framework/simulator.h"

namespace rigflow {

class CsvWriter : public ResultSink {
 public:
  explicit CsvWriter(const std::string& path);  // throws UserError if the file cannot be opened
  void begin(const std::vector<std::string>& labels) override;
  void write(double t, const double* values) override;
  void end() override;

 private:
  std::string path_;
  std::ofstream out_;
  size_t columns_ = 0;
};

}  // namespace rigflow
