#include "framework/csv_writer.h"

#include <cstdio>

#include "framework/error.h"

namespace rigflow {

CsvWriter::CsvWriter(const std::string& path) : path_(path), out_(path) {
  if (!out_) throw UserError("cannot write '" + path + "'");
}

void CsvWriter::begin(const std::vector<std::string>& labels) {
  columns_ = labels.size();
  out_ << "t";
  for (const auto& label : labels) out_ << "," << label;
  out_ << "\n";
}

void CsvWriter::write(double t, const double* values) {
  char number[32];
  std::snprintf(number, sizeof number, "%.17g", t);
  out_ << number;
  for (size_t i = 0; i < columns_; ++i) {
    std::snprintf(number, sizeof number, "%.17g", values[i]);
    out_ << ',' << number;
  }
  out_ << '\n';
}

void CsvWriter::end() { out_.flush(); }

}  // namespace rigflow
