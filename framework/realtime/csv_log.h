// A LogConsumer writing CSV (optional '#' comment lines, a header of column names, then one
// row per tick at full precision). Runs on the executor's writer thread, never on the loop thread.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/realtime/realtime_executor.h"

namespace rigflow::realtime {

class CsvLog : public LogConsumer {
 public:
  // `preamble`: lines written first, each as a comment "# LINE" (what `rigflow replay` needs).
  explicit CsvLog(const std::string& path, const std::vector<std::string>& preamble = {})
      : file_(std::fopen(path.c_str(), "w")) {
    if (!file_) throw std::runtime_error("cannot write the log file " + path);
    for (const std::string& line : preamble) std::fprintf(file_, "# %s\n", line.c_str());
  }
  ~CsvLog() override {
    if (file_) std::fclose(file_);
  }
  void begin(const std::vector<std::string>& columns) override {
    width_ = columns.size();
    for (std::size_t i = 0; i < columns.size(); ++i) std::fprintf(file_, "%s%s", i ? "," : "", columns[i].c_str());
    std::fputc('\n', file_);
  }
  void record(const double* values) override {
    // %.17g round-trips every double exactly, so a replay reads back the very same numbers.
    for (std::size_t i = 0; i < width_; ++i) std::fprintf(file_, "%s%.17g", i ? "," : "", values[i]);
    std::fputc('\n', file_);
    ++rows_;
  }
  void end() override { std::fflush(file_); }
  long rows() const { return rows_; }

 private:
  std::FILE* file_;
  std::size_t width_ = 0;
  long rows_ = 0;
};

}  // namespace rigflow::realtime
