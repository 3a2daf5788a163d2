#include "blocks/math/lookup_table.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "blocks/data_file.h"
#include "framework/values.h"

namespace rigflow {

namespace {

// "" if `breakpoints` may serve as an axis, else what is wrong with it.
std::string breakpoints_problem(const Eigen::VectorXd& breakpoints, const std::string& key) {
  if (breakpoints.size() < 2) return "'" + key + "' needs at least two breakpoints";
  for (Eigen::Index i = 0; i < breakpoints.size(); ++i)
    if (!std::isfinite(breakpoints[i])) return "'" + key + "' must be finite";
  for (Eigen::Index i = 1; i < breakpoints.size(); ++i)
    if (!(breakpoints[i] > breakpoints[i - 1]))
      return "'" + key + "' must be strictly increasing: element " + std::to_string(i) + " (" + number_text(breakpoints[i]) +
             ") does not exceed the one before it (" + number_text(breakpoints[i - 1]) + ")";
  return "";
}

void require_axis(const Eigen::VectorXd& breakpoints, const std::string& key) {
  const std::string problem = breakpoints_problem(breakpoints, key);
  if (!problem.empty()) throw std::invalid_argument(problem);
}

}  // namespace

TableAxis::TableAxis(const Eigen::VectorXd& breakpoints, Interpolation interpolation, bool extrapolate)
    : breakpoints_(breakpoints), interpolation_(interpolation), extrapolate_(extrapolate) {
  const int n = size();
  if (interpolation == Interpolation::kNearest) {
    for (int i = 0; i + 1 < n; ++i) edges_.push_back(0.5 * (breakpoints[i] + breakpoints[i + 1]));
  } else if (interpolation == Interpolation::kLinear && extrapolate) {
    for (int i = 1; i + 1 < n; ++i) edges_.push_back(breakpoints[i]);
  } else {
    for (int i = 0; i < n; ++i) edges_.push_back(breakpoints[i]);
  }
}

int TableAxis::interval(double u, int current) const {
  const int below = static_cast<int>(std::lower_bound(edges_.begin(), edges_.end(), u) - edges_.begin());
  const int at_or_below = static_cast<int>(std::upper_bound(edges_.begin(), edges_.end(), u) - edges_.begin());
  if (below == at_or_below) return below;
  // u is on an edge: the side an event put it on stands.
  return current >= below && current <= at_or_below ? current : at_or_below;
}

// Never exactly zero (as in crossing_side.h): an input exactly on an edge counts as inside its
// interval, so that leaving it is a change of sign. CVODE does not report a function that is
// exactly zero where an integration starts: a ramp from the first breakpoint stayed below it.
double TableAxis::lower_edge_crossing(double u, int interval) const {
  if (interval == 0) return 1.0;
  const double z = u - edges_[interval - 1];
  return z != 0.0 ? z : 1.0;
}

double TableAxis::upper_edge_crossing(double u, int interval) const {
  if (interval == static_cast<int>(edges_.size())) return -1.0;
  const double z = u - edges_[interval];
  return z != 0.0 ? z : -1.0;
}

void TableAxis::locate(double u, int interval, int& j, double& w) const {
  const int n = size();
  const auto between = [&](int k) {
    j = k;
    w = (u - breakpoints_[k]) / (breakpoints_[k + 1] - breakpoints_[k]);
  };
  const auto at = [&](int k) {  // exactly table[k]
    j = std::min(k, n - 2);
    w = k == n - 1 ? 1.0 : 0.0;
  };
  switch (interpolation_) {
    case Interpolation::kLinear:
      if (extrapolate_) return between(interval);
      if (interval == 0) return at(0);
      if (interval == n) return at(n - 1);
      return between(interval - 1);
    case Interpolation::kPrevious:
      return at(interval == 0 ? 0 : interval - 1);
    case Interpolation::kNearest:
      return at(interval);
  }
}

LookupTable::LookupTable(const Eigen::VectorXd& breakpoints, const Eigen::MatrixXd& table, Interpolation interpolation,
                         bool extrapolate)
    : two_d_(false) {
  require_axis(breakpoints, "breakpoints");
  // A row of values (one per breakpoint) is the scalar table as much as a column is.
  const Eigen::MatrixXd rows = table.rows() == 1 && table.cols() == breakpoints.size() ? table.transpose() : table;
  vector_valued_ = rows.cols() > 1;
  if (rows.rows() != breakpoints.size())
    throw std::invalid_argument(vector_valued_ ? "'table' has " + std::to_string(rows.rows()) +
                                                     " rows but 'breakpoints' has " + std::to_string(breakpoints.size()) +
                                                     " (one row per breakpoint)"
                                               : "'table' has " + std::to_string(rows.size()) +
                                                     " values but 'breakpoints' has " + std::to_string(breakpoints.size()));
  columns_ = static_cast<int>(rows.cols());
  axes_.emplace_back(breakpoints, interpolation, extrapolate);
  table_ = declare_parameter("table", row_major(rows));
  if (vector_valued_) {
    declare_input("in", 1);
    declare_output("out", columns_, Feedthrough::kAll);
    declare_modes(1);
    declare_zero_crossings(2);
  } else {
    declare_input("in");
    declare_output("out", kInheritedWidth, Feedthrough::kAll);
  }
}

LookupTable::LookupTable(const Eigen::VectorXd& breakpoints, std::vector<std::string> rows_from, int width,
                         Interpolation interpolation, bool extrapolate)
    : two_d_(false), vector_valued_(true), columns_(width), rows_from_(std::move(rows_from)) {
  require_axis(breakpoints, "breakpoints");
  if (static_cast<Eigen::Index>(rows_from_.size()) != breakpoints.size())
    throw std::invalid_argument("'rows_from' names " + std::to_string(rows_from_.size()) + " blocks but 'breakpoints' has " +
                                std::to_string(breakpoints.size()) + " (one block per breakpoint)");
  if (width < 1) throw std::invalid_argument("'width' must be at least 1");
  axes_.emplace_back(breakpoints, interpolation, extrapolate);
  table_ = declare_parameter("table", Eigen::VectorXd::Zero(breakpoints.size() * width));
  declare_input("in", 1);
  declare_output("out", width, Feedthrough::kAll);
  declare_modes(1);
  declare_zero_crossings(2);
}

std::vector<DesignDependency> LookupTable::design_dependencies() const {
  std::vector<DesignDependency> dependencies;
  for (const std::string& name : rows_from_) dependencies.push_back({"rows_from", name});
  return dependencies;
}

std::shared_ptr<const DesignResult> LookupTable::design(DesignContext& context) const {
  Eigen::VectorXd table(static_cast<Eigen::Index>(rows_from_.size()) * columns_);
  for (size_t i = 0; i < rows_from_.size(); ++i) {
    const auto& feedback = context.dependency_design_as<StateFeedbackDesign>(
        static_cast<int>(i), "a state feedback whose gain fills a row (lqr, dlqr, bicycle_turn_lqr)");
    if (feedback.K.size() != columns_)
      throw std::invalid_argument("'rows_from': the gain of '" + rows_from_[i] + "' is " + std::to_string(feedback.K.rows()) +
                                  "x" + std::to_string(feedback.K.cols()) + ", " + std::to_string(feedback.K.size()) +
                                  " values, but 'width' is " +
                                  std::to_string(columns_));
    table.segment(static_cast<Eigen::Index>(i) * columns_, columns_) = row_major(feedback.K);
  }
  context.set_parameter(table_, std::move(table));
  return nullptr;
}

LookupTable::LookupTable(const Eigen::VectorXd& row_breakpoints, const Eigen::VectorXd& column_breakpoints,
                         const Eigen::MatrixXd& table, Interpolation interpolation, bool extrapolate)
    : two_d_(true) {
  require_axis(row_breakpoints, "row_breakpoints");
  require_axis(column_breakpoints, "column_breakpoints");
  if (table.rows() != row_breakpoints.size() || table.cols() != column_breakpoints.size())
    throw std::invalid_argument("'table' is " + std::to_string(table.rows()) + " x " + std::to_string(table.cols()) +
                                " but the breakpoints make it " + std::to_string(row_breakpoints.size()) + " x " +
                                std::to_string(column_breakpoints.size()));
  axes_.emplace_back(row_breakpoints, interpolation, extrapolate);
  axes_.emplace_back(column_breakpoints, interpolation, extrapolate);
  columns_ = static_cast<int>(table.cols());
  table_ = declare_parameter("table", row_major(table));
  declare_input("row", 1);
  declare_input("column", 1);
  declare_output("out", 1, Feedthrough::kAll);
  declare_modes(2);
  declare_zero_crossings(4);
}

void LookupTable::resolve_widths(const std::vector<int>& input_widths) {
  Block::resolve_widths(input_widths);
  if (!two_d_ && !vector_valued_) {
    declare_modes(inputs()[0].width);
    declare_zero_crossings(2 * inputs()[0].width);
  }
}

int LookupTable::coordinates() const { return two_d_ ? 2 : vector_valued_ ? 1 : inputs()[0].width; }

double LookupTable::coordinate(const Context& context, int c) const {
  return two_d_ ? context.input(c)[0] : context.input(0)[c];
}

void LookupTable::calc_outputs(const Context& context) const {
  const int* mode = context.modes();
  double* out = context.output(0);
  if (two_d_) {
    int r, c;
    double wr, wc;
    axes_[0].locate(coordinate(context, 0), mode[0], r, wr);
    axes_[1].locate(coordinate(context, 1), mode[1], c, wc);
    const auto row = [&](int i) { return (1.0 - wc) * entry(context, i, c) + wc * entry(context, i, c + 1); };
    out[0] = (1.0 - wr) * row(r) + wr * row(r + 1);
    return;
  }
  if (vector_valued_) {
    int j;
    double w;
    axes_[0].locate(coordinate(context, 0), mode[0], j, w);
    for (int c = 0; c < columns_; ++c) out[c] = (1.0 - w) * entry(context, j, c) + w * entry(context, j + 1, c);
    return;
  }
  for (int e = 0; e < coordinates(); ++e) {
    int j;
    double w;
    axes_[0].locate(coordinate(context, e), mode[e], j, w);
    out[e] = (1.0 - w) * entry(context, j, 0) + w * entry(context, j + 1, 0);
  }
}

void LookupTable::calc_zero_crossings(const Context& context) const {
  const int* mode = context.modes();
  double* z = context.zero_crossings();
  for (int c = 0; c < coordinates(); ++c) {
    const double u = coordinate(context, c);
    z[2 * c] = axis(c).lower_edge_crossing(u, mode[c]);
    z[2 * c + 1] = axis(c).upper_edge_crossing(u, mode[c]);
  }
}

void LookupTable::update_modes(const Context& context) const {
  int* mode = context.modes();
  for (int c = 0; c < coordinates(); ++c) mode[c] = axis(c).interval(coordinate(context, c), mode[c]);
}

void LookupTable::on_zero_crossing(const Context& context, int index, int direction) const {
  int& mode = context.modes()[index / 2];
  const int last = axis(index / 2).intervals() - 1;
  if (index % 2 == 0 && direction < 0 && mode > 0) --mode;
  if (index % 2 == 1 && direction > 0 && mode < last) ++mode;
}

namespace {

Interpolation interpolation_of(const BlockParameters& p) {
  const std::string word = p.text("interpolation", "linear");
  if (word == "linear") return Interpolation::kLinear;
  if (word == "nearest") return Interpolation::kNearest;
  if (word == "previous") return Interpolation::kPrevious;
  p.fail("interpolation", "'interpolation' must be linear, nearest or previous, not '" + word + "'");
}

bool extrapolate_of(const BlockParameters& p, Interpolation interpolation) {
  const std::string word = p.text("outside", "clip");
  if (word != "clip" && word != "extrapolate") p.fail("outside", "'outside' must be clip or extrapolate, not '" + word + "'");
  if (word == "extrapolate" && interpolation != Interpolation::kLinear)
    p.fail("outside", "'outside: extrapolate' needs linear interpolation");
  return word == "extrapolate";
}

void check_axis(const BlockParameters& p, const std::string& key, const Eigen::VectorXd& breakpoints) {
  const std::string problem = breakpoints_problem(breakpoints, key);
  if (!problem.empty()) p.fail(key, problem);
}

// A table read from a CSV file (layout in lookup_table.h). Errors are placed in the file.
struct FileTable {
  bool two_d = false;
  Eigen::VectorXd rows, columns;  // 1-D: the breakpoints in `rows`
  Eigen::MatrixXd table;          // 1-D: one column
};

// Refuses breakpoints that are fewer than two, not finite or not strictly increasing, each at the
// place in the file it was read from.
void check_file_axis(const std::vector<double>& values, const std::vector<SourceLocation>& places,
                     const SourceLocation& whole, const std::string& what) {
  if (values.size() < 2) throw UserError(whole, what + " need at least two values, not " + std::to_string(values.size()));
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) throw UserError(places[i], what + " must be finite");
    if (i > 0 && !(values[i] > values[i - 1]))
      throw UserError(places[i], what + " must be strictly increasing: " + number_text(values[i]) +
                                     " does not exceed the one before it (" + number_text(values[i - 1]) + ")");
  }
}

FileTable read_table_file(const std::string& path, const SourceLocation& referenced_from) {
  if (std::filesystem::path(path).extension() != ".csv")
    throw UserError(referenced_from, "a table file is a CSV file (.csv), not '" + path + "'");
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw UserError(referenced_from, "cannot read '" + path + "': no such file");
  std::vector<std::vector<double>> rows;
  std::vector<SourceLocation> row_places;
  const CsvLine header = read_csv_rows_with_header(
      path,
      [&](const CsvLine& line) {
        std::vector<double>& row = rows.emplace_back();
        for (size_t i = 0; i < line.cells.size(); ++i)
          row.push_back(parse_csv_number(line.cells[i], {path, line.line, line.columns[i]}));
        row_places.push_back({path, line.line, line.columns[0]});
      },
      referenced_from);
  const SourceLocation at_header{path, header.line, 1};
  const size_t width = header.cells.size();
  if (width < 2)
    throw UserError(at_header, "a table file has two columns (breakpoints, values: a 1-D table) or a header of column "
                               "breakpoints over rows of a row breakpoint and its values (a 2-D table), not one column");
  FileTable file;
  file.two_d = width > 2;
  std::vector<double> row_breakpoints;
  for (const auto& row : rows) row_breakpoints.push_back(row[0]);
  check_file_axis(row_breakpoints, row_places, at_header, file.two_d ? "the row breakpoints (first column)" : "the breakpoints (first column)");
  file.rows = Eigen::Map<const Eigen::VectorXd>(row_breakpoints.data(), static_cast<Eigen::Index>(row_breakpoints.size()));
  if (file.two_d) {
    std::vector<double> column_breakpoints;
    std::vector<SourceLocation> column_places;
    for (size_t i = 1; i < width; ++i) {
      column_places.push_back({path, header.line, header.columns[i]});
      column_breakpoints.push_back(parse_csv_number(header.cells[i], column_places.back()));
    }
    check_file_axis(column_breakpoints, column_places, at_header, "the column breakpoints (header)");
    file.columns = Eigen::Map<const Eigen::VectorXd>(column_breakpoints.data(),
                                                     static_cast<Eigen::Index>(column_breakpoints.size()));
  }
  file.table.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(width - 1));
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 1; c < width; ++c)
      file.table(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c - 1)) = rows[r][c];
  return file;
}

std::unique_ptr<Block> from_table_file(const BlockParameters& p, Interpolation interpolation, bool extrapolate) {
  for (const char* key : {"breakpoints", "row_breakpoints", "column_breakpoints", "table"})
    if (p.has(key)) p.fail(key, "give 'table_file' or the breakpoints and 'table' in the diagram, not both");
  FileTable file;
  read_placed_at(p, "table_file", [&](const std::string& path) { file = read_table_file(path, p.where("table_file")); });
  if (file.two_d) return std::make_unique<LookupTable>(file.rows, file.columns, file.table, interpolation, extrapolate);
  return std::make_unique<LookupTable>(file.rows, Eigen::MatrixXd(file.table.col(0)), interpolation, extrapolate);
}

// A gain schedule: the rows are the gains the named blocks design.
std::unique_ptr<Block> gain_schedule(const BlockParameters& p, const Eigen::VectorXd& breakpoints,
                                     Interpolation interpolation, bool extrapolate) {
  if (p.has("table")) p.fail("table", "give 'table' or 'rows_from', not both");
  std::vector<std::string> names;
  const YAML::Node list = p.raw("rows_from");
  if (!list.IsSequence()) p.fail("rows_from", "'rows_from' must be a list of block names, one per breakpoint");
  for (const YAML::Node& name : list) {
    if (!name.IsScalar()) p.fail("rows_from", "'rows_from' must be a list of block names, one per breakpoint");
    names.push_back(name.Scalar());
  }
  if (static_cast<Eigen::Index>(names.size()) != breakpoints.size())
    p.fail("rows_from", "'rows_from' names " + std::to_string(names.size()) + " blocks but 'breakpoints' has " +
                            std::to_string(breakpoints.size()) + " (one block per breakpoint)");
  if (!p.has("width")) p.fail("rows_from", "'rows_from' needs 'width', the number of values in each gain (m n)");
  const int width = p.integer("width");
  if (width < 1) p.fail("width", "'width' must be at least 1");
  return std::make_unique<LookupTable>(breakpoints, std::move(names), width, interpolation, extrapolate);
}

}  // namespace

void register_lookup_table(BlockRegistry& registry) {
  registry.add(
      {"lookup_table", "math",
       "A 1-D or 2-D table: linear, nearest or previous interpolation, clipped or extrapolated; its breakpoints are located exactly.",
       {{"in", "inherited", "1-D: the value looked up, per element"},
        {"row", "1", "2-D: the value looked up along row_breakpoints"},
        {"column", "1", "2-D: the value looked up along column_breakpoints"}},
       {{"out", "width of in (1-D), the row length (1-D, vector-valued), 1 (2-D)", "the interpolated table value"}},
       {{"breakpoints", "vector", "", "1-D: strictly increasing, at least two", "inherited"},
        {"row_breakpoints", "vector", "", "2-D: strictly increasing, one per table row", "inherited"},
        {"column_breakpoints", "vector", "", "2-D: strictly increasing, one per table column", "inherited"},
        {"table", "vector or matrix", "",
         "1-D: one value per breakpoint, or a matrix of one row per breakpoint (a vector-valued table, scalar "
         "input); 2-D: rows by columns",
         "any"},
        {"rows_from", "list of block names", "",
         "1-D, instead of table: one state feedback block per breakpoint (lqr, dlqr, bicycle_turn_lqr); row i is "
         "the gain K the i-th designs, row-major (a gain schedule, filled in the design stage)",
         "none"},
        {"width", "integer", "", "with rows_from: the number of values in each gain, m n (the output's width)", "1"},
        {"table_file", "string", "",
         "instead of the breakpoints and table: a CSV file, relative to the folder of the diagram file; 1-D: two "
         "columns, breakpoint and value, under a header of names; 2-D: a header of a label and the column "
         "breakpoints, then one row per row breakpoint: the breakpoint and its values (numbers in SI)",
         "none"},
        {"interpolation", "one of: linear, nearest, previous", "linear",
         "previous: the value at the breakpoint at or below", "none"},
        {"outside", "one of: clip, extrapolate", "clip", "beyond the ends: the end value, or the end segment continued",
         "none"}},
       "1-D: out = table[j] + (in - b[j]) (table[j+1] - table[j]) / (b[j+1] - b[j]) for b[j] <= in < b[j+1] "
       "(linear); 2-D: bilinear in the cell of (row, column)",
       UnitFlow::kFromParameter, "table"},
      [](const BlockParameters& p) -> std::unique_ptr<Block> {
        const Interpolation interpolation = interpolation_of(p);
        const bool extrapolate = extrapolate_of(p, interpolation);
        if (p.has("table_file")) return from_table_file(p, interpolation, extrapolate);
        if (p.has("breakpoints")) {
          if (p.has("row_breakpoints") || p.has("column_breakpoints"))
            p.fail("breakpoints", "give 'breakpoints' (1-D) or 'row_breakpoints' and 'column_breakpoints' (2-D), not both");
          const Eigen::VectorXd breakpoints = p.vector("breakpoints");
          check_axis(p, "breakpoints", breakpoints);
          if (p.has("rows_from")) return gain_schedule(p, breakpoints, interpolation, extrapolate);
          if (p.has("width")) p.fail("width", "'width' goes with 'rows_from'; a given table's rows set the width");
          const Eigen::MatrixXd table = p.matrix("table");
          const bool scalar = table.rows() == 1 || table.cols() == 1;
          if (scalar && table.size() != breakpoints.size())
            p.fail("table", "'table' has " + std::to_string(table.size()) + " values but 'breakpoints' has " +
                                std::to_string(breakpoints.size()));
          if (!scalar && table.rows() != breakpoints.size())
            p.fail("table", "'table' has " + std::to_string(table.rows()) + " rows but 'breakpoints' has " +
                                std::to_string(breakpoints.size()) + " (one row per breakpoint)");
          return std::make_unique<LookupTable>(breakpoints, table, interpolation, extrapolate);
        }
        if (!p.has("row_breakpoints") || !p.has("column_breakpoints"))
          p.fail("", "a lookup_table needs 'breakpoints' (1-D), 'row_breakpoints' and 'column_breakpoints' (2-D), or "
                     "'table_file'");
        const Eigen::VectorXd rows = p.vector("row_breakpoints"), columns = p.vector("column_breakpoints");
        check_axis(p, "row_breakpoints", rows);
        check_axis(p, "column_breakpoints", columns);
        const Eigen::MatrixXd table = p.matrix("table");
        if (table.rows() != rows.size() || table.cols() != columns.size())
          p.fail("table", "'table' is " + std::to_string(table.rows()) + " x " + std::to_string(table.cols()) +
                              " but the breakpoints make it " + std::to_string(rows.size()) + " x " +
                              std::to_string(columns.size()));
        return std::make_unique<LookupTable>(rows, columns, table, interpolation, extrapolate);
      });
}

}  // namespace rigflow
