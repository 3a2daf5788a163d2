#include "framework/plot/result_file.h"

#include <matio.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/error.h"

namespace rigflow::plot {

int ResultData::column(const std::string& label) const {
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == label) return static_cast<int>(i);
  return -1;
}

std::string events_sidecar_path(const std::string& results_path) {
  const std::filesystem::path p(results_path);
  std::filesystem::path out = p;
  out.replace_extension();
  return out.string() + ".events.csv";
}

std::string units_sidecar_path(const std::string& results_path) {
  std::filesystem::path out(results_path);
  out.replace_extension();
  return out.string() + ".units.csv";
}

std::vector<std::string> column_units(const CompiledDiagram& compiled) {
  std::vector<std::string> units;
  for (const auto& logged : compiled.diagram().logged())
    for (int i = 0; i < logged.source.width; ++i)
      units.push_back(logged.units.empty() ? "" : logged.units.size() == 1 ? logged.units[0] : logged.units[i]);
  return units;
}

void write_units(const std::string& path, const std::vector<std::string>& labels, const std::vector<std::string>& units) {
  std::ofstream out(path);
  if (!out) throw UserError("cannot write '" + path + "'");
  out << "signal,unit\n";
  for (size_t i = 0; i < labels.size() && i < units.size(); ++i)
    if (!units[i].empty()) out << labels[i] << ',' << units[i] << '\n';
  if (!out) throw UserError("cannot write '" + path + "'");
}

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

double parse_number(const std::string& text, const SourceLocation& where) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    throw UserError(where, "'" + text + "' is not a number");
  return v;  // "nan" and "inf" parse: a run that failed keeps its rows
}

// Calls row(cells, line_number, column_of_each_cell) for every data line after the header.
template <typename Row>
std::vector<std::string> read_csv(const std::string& path, Row row) {
  std::ifstream in(path);
  if (!in) throw UserError("cannot read '" + path + "'");
  std::string line;
  std::vector<std::string> header;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    if (cells.size() != header.size())
      throw UserError(SourceLocation{path, number, 1}, "row has " + std::to_string(cells.size()) +
                                                           " fields, the header has " + std::to_string(header.size()));
    std::vector<int> columns(cells.size());
    int col = 1;
    for (size_t i = 0; i < cells.size(); ++i) columns[i] = col, col += static_cast<int>(cells[i].size()) + 1;
    row(cells, number, columns);
  }
  if (header.empty()) throw UserError(SourceLocation{path, 1, 1}, "no header line");
  return header;
}

ResultData read_csv_results(const std::string& path) {
  ResultData data;
  const auto header = read_csv(path, [&](const std::vector<std::string>& cells, int line, const std::vector<int>& cols) {
    if (data.columns.empty()) data.columns.resize(cells.size() - 1);
    data.x.push_back(parse_number(cells[0], SourceLocation{path, line, cols[0]}));
    for (size_t i = 1; i < cells.size(); ++i)
      data.columns[i - 1].push_back(parse_number(cells[i], SourceLocation{path, line, cols[i]}));
  });
  if (header.size() < 2) throw UserError(SourceLocation{path, 1, 1}, "no signal columns (only '" + header[0] + "')");
  data.x_label = header[0];
  data.labels.assign(header.begin() + 1, header.end());
  data.columns.resize(data.labels.size());
  return data;
}

struct MatFile {
  mat_t* file;
  ~MatFile() { Mat_Close(file); }
};

struct MatVar {
  matvar_t* var;
  ~MatVar() { Mat_VarFree(var); }
};

ResultData read_mat_results(const std::string& path) {
  MatFile mat{Mat_Open(path.c_str(), MAT_ACC_RDONLY)};
  if (!mat.file) throw UserError("cannot read '" + path + "' as a MATLAB file");
  auto read = [&](const char* name) {
    matvar_t* v = Mat_VarRead(mat.file, name);
    if (!v) throw UserError(path + ": error: no variable '" + std::string(name) + "' (not written by rigflow run?)");
    return v;
  };
  MatVar t{read("t")}, signals{read("signals")}, labels{read("labels")};
  if (t.var->class_type != MAT_C_DOUBLE || signals.var->class_type != MAT_C_DOUBLE || labels.var->class_type != MAT_C_CELL)
    throw UserError(path + ": error: t and signals must be double matrices and labels a cell array");
  const size_t rows = t.var->dims[0] * t.var->dims[1];
  const size_t cols = signals.var->dims[1];
  if (signals.var->dims[0] != rows && !(rows == 0))
    throw UserError(path + ": error: signals has " + std::to_string(signals.var->dims[0]) + " rows, t has " +
                    std::to_string(rows));
  ResultData data;
  const auto* tv = static_cast<const double*>(t.var->data);
  const auto* sv = static_cast<const double*>(signals.var->data);
  data.x.assign(tv, tv + rows);
  for (size_t c = 0; c < cols; ++c) {
    matvar_t* cell = Mat_VarGetCell(labels.var, static_cast<int>(c));
    if (!cell || cell->class_type != MAT_C_CHAR) throw UserError(path + ": error: label " + std::to_string(c) + " is not text");
    const size_t n = cell->dims[0] * cell->dims[1];
    data.labels.emplace_back(static_cast<const char*>(cell->data), n);
    data.columns.emplace_back(sv + c * rows, sv + (c + 1) * rows);  // column-major
  }
  return data;
}

}  // namespace

std::vector<ResultEvent> read_events(const std::string& path) {
  std::vector<ResultEvent> events;
  const auto header = read_csv(path, [&](const std::vector<std::string>& cells, int line, const std::vector<int>& cols) {
    if (cells.size() != 4) throw UserError(SourceLocation{path, 1, 1}, "expected the header t,block,crossing,direction");
    ResultEvent e;
    e.t = parse_number(cells[0], SourceLocation{path, line, cols[0]});
    e.block = cells[1];
    e.crossing = static_cast<int>(parse_number(cells[2], SourceLocation{path, line, cols[2]}));
    e.direction = static_cast<int>(parse_number(cells[3], SourceLocation{path, line, cols[3]}));
    events.push_back(e);
  });
  if (header != std::vector<std::string>{"t", "block", "crossing", "direction"})
    throw UserError(SourceLocation{path, 1, 1}, "expected the header t,block,crossing,direction");
  return events;
}

ResultData from_table(const ResultTable& table, std::vector<ResultEvent> events, std::string path) {
  ResultData data;
  data.path = std::move(path);
  data.x = table.times();
  data.labels = table.labels();
  for (const auto& label : data.labels) data.columns.push_back(table.series(label));
  data.events = std::move(events);
  data.units.assign(data.labels.size(), "");
  return data;
}

std::vector<ResultEvent> fired_events(const Simulator& simulator, const CompiledDiagram& compiled) {
  std::vector<ResultEvent> events;
  for (const auto& f : simulator.fired_crossings())
    events.push_back(ResultEvent{f.t, compiled.diagram().block(f.block).name(), f.crossing, f.direction});
  return events;
}

void write_events(const std::string& path, const std::vector<ResultEvent>& events) {
  std::ofstream out(path);
  if (!out) throw UserError("cannot write '" + path + "'");
  out << "t,block,crossing,direction\n";
  char t[32];
  for (const auto& e : events) {
    std::snprintf(t, sizeof t, "%.17g", e.t);
    out << t << ',' << e.block << ',' << e.crossing << ',' << (e.direction > 0 ? "1" : "-1") << '\n';
  }
  if (!out) throw UserError("cannot write '" + path + "'");
}

ResultData read_results(const std::string& path) {
  if (!std::filesystem::exists(path)) throw UserError("cannot read '" + path + "': no such file");
  ResultData data;
  if (ends_with(path, ".mat")) {
    data = read_mat_results(path);
  } else if (ends_with(path, ".csv")) {
    data = read_csv_results(path);
  } else {
    throw UserError("cannot read '" + path + "': a result file's name ends in .csv or .mat");
  }
  data.path = path;
  const std::string sidecar = events_sidecar_path(path);
  if (sidecar != path && std::filesystem::exists(sidecar)) data.events = read_events(sidecar);
  data.units.assign(data.labels.size(), "");
  const std::string units = units_sidecar_path(path);
  if (units != path && std::filesystem::exists(units)) {
    const auto header = read_csv(units, [&](const std::vector<std::string>& cells, int line, const std::vector<int>&) {
      if (cells.size() != 2) throw UserError(SourceLocation{units, line, 1}, "expected signal,unit");
      const int c = data.column(cells[0]);
      if (c < 0) throw UserError(SourceLocation{units, line, 1}, "no column '" + cells[0] + "' in " + path);
      data.units[c] = cells[1];
    });
    if (header != std::vector<std::string>{"signal", "unit"})
      throw UserError(SourceLocation{units, 1, 1}, "expected the header signal,unit");
  }
  return data;
}

}  // namespace rigflow::plot
