#include "framework/mat_writer.h"

#include <matio.h>

#include <cctype>

#include "framework/error.h"

namespace rigflow {

std::string matlab_name(const std::string& label) {
  std::string name;
  for (char c : label) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    if (keep) {
      name += c;
    } else if (c != ']' && !name.empty() && name.back() != '_') {
      name += '_';
    }
  }
  while (!name.empty() && name.back() == '_') name.pop_back();
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) name = "s_" + name;
  return name.substr(0, 63);  // MATLAB's limit on variable names
}

namespace {

void write_matrix(mat_t* file, const char* name, size_t rows, size_t cols, const double* column_major) {
  size_t dims[2] = {rows, cols};
  matvar_t* var = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(column_major),
                                MAT_F_DONT_COPY_DATA);
  Mat_VarWrite(file, var, MAT_COMPRESSION_NONE);
  Mat_VarFree(var);
}

}  // namespace

void write_mat_file(const std::string& path, const ResultTable& table) {
  mat_t* file = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  if (!file) throw UserError("cannot write '" + path + "'");
  const size_t rows = static_cast<size_t>(table.rows());
  const size_t cols = table.labels().size();
  write_matrix(file, "t", rows, 1, table.times().data());
  std::vector<double> signals(rows * cols);
  for (size_t c = 0; c < cols; ++c)
    for (size_t r = 0; r < rows; ++r) signals[c * rows + r] = table.value(static_cast<int>(r), static_cast<int>(c));
  write_matrix(file, "signals", rows, cols, signals.data());
  for (size_t c = 0; c < cols; ++c)
    write_matrix(file, matlab_name(table.labels()[c]).c_str(), rows, 1, signals.data() + c * rows);
  // labels: a 1 x M cell array of char row vectors
  size_t cell_dims[2] = {1, cols};
  matvar_t* cell = Mat_VarCreate("labels", MAT_C_CELL, MAT_T_CELL, 2, cell_dims, nullptr, 0);
  for (size_t c = 0; c < cols; ++c) {
    const std::string& label = table.labels()[c];
    size_t dims[2] = {1, label.size()};
    matvar_t* text = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(label.data()),
                                   0);  // copied
    Mat_VarSetCell(cell, static_cast<int>(c), text);
  }
  Mat_VarWrite(file, cell, MAT_COMPRESSION_NONE);
  Mat_VarFree(cell);
  Mat_Close(file);
}

}  // namespace rigflow
