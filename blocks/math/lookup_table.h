// lookup_table: a 1-D or 2-D table with linear, nearest or previous interpolation, clipped or
// extrapolated outside the breakpoints. Every place where the formula changes (a breakpoint, or
// a midpoint for nearest) is an event, so the solver never steps across a kink or a jump.
//   1-D: input in (inherited width, the table applied per element), output out (width of in);
//        parameters breakpoints (strictly increasing, at least 2), table (one value per breakpoint)
//   1-D with vector values: table a matrix with one row per breakpoint; input in (1), output out
//        (the row length), each element interpolated along the breakpoints. Instead of `table`,
//        rows_from names one state feedback block per breakpoint (lqr, dlqr, bicycle_turn_lqr) and
//        width gives the row length: row i is the gain K of the i-th design, row-major, filled in
//        the design stage (a gain schedule).
//   2-D: inputs row and column (1 each), output out (1); parameters row_breakpoints,
//        column_breakpoints, table (a matrix, one row per row breakpoint)
//   table_file (instead of the breakpoints and table): a CSV file, relative to the folder of the
//        diagram file, read when the diagram is built; numbers in SI. Its width tells the layout:
//        1-D, two columns: a header of two names, then one row per breakpoint: breakpoint, value
//          speed,gain
//          2,0.5
//        2-D, three columns or more: a header of a label and the column breakpoints, then one row
//        per row breakpoint: the breakpoint and the table's values along the columns
//          speed\lean,-0.1,0,0.1
//          2,1,2,3
//        Every row has the header's width, and both axes are held to the rules above; each error
//        is placed at table_file, with the place in the CSV file in its message.
//   interpolation: linear (default) | nearest | previous (the value at the breakpoint at or below)
//   outside: clip (default: the end value) | extrapolate (linear only: the end segment continued)
//   modes: per looked-up coordinate, the interval between formula changes it is in
//   zero crossings: two per coordinate, the interval's lower and upper edge
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "framework/design.h"
#include "framework/registry.h"

namespace rigflow {

enum class Interpolation { kLinear, kNearest, kPrevious };

// One axis of a table: where the formula changes, and how an interval and a coordinate map to a
// pair of neighbouring breakpoints and a weight.
class TableAxis {
 public:
  TableAxis(const Eigen::VectorXd& breakpoints, Interpolation interpolation, bool extrapolate);
  int size() const { return static_cast<int>(breakpoints_.size()); }
  int intervals() const { return static_cast<int>(edges_.size()) + 1; }
  // The interval u lies in; exactly on an edge, `current` stands if it is one of the two sides.
  int interval(double u, int current) const;
  double lower_edge_crossing(double u, int interval) const;  // u - edge below (positive if none)
  double upper_edge_crossing(double u, int interval) const;  // u - edge above (negative if none)
  // The value as (1 - w) table[j] + w table[j + 1], 0 <= j < size() - 1.
  void locate(double u, int interval, int& j, double& w) const;

 private:
  Eigen::VectorXd breakpoints_;
  std::vector<double> edges_;
  Interpolation interpolation_;
  bool extrapolate_;
};

class LookupTable : public Block {
 public:
  // 1-D: one value per breakpoint (a row or a column) is applied per element of `in`; a matrix of
  // one row per breakpoint and two or more columns is a vector per breakpoint, looked up by a
  // scalar `in`.
  LookupTable(const Eigen::VectorXd& breakpoints, const Eigen::MatrixXd& table, Interpolation interpolation,
              bool extrapolate);
  // 1-D with vector values of `width`, the rows the gains of the blocks `rows_from` designed.
  LookupTable(const Eigen::VectorXd& breakpoints, std::vector<std::string> rows_from, int width,
              Interpolation interpolation, bool extrapolate);
  LookupTable(const Eigen::VectorXd& row_breakpoints, const Eigen::VectorXd& column_breakpoints,
              const Eigen::MatrixXd& table, Interpolation interpolation, bool extrapolate);
  std::string type_name() const override { return "lookup_table"; }
  void calc_outputs(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;
  void resolve_widths(const std::vector<int>& input_widths) override;
  std::vector<DesignDependency> design_dependencies() const override;
  std::shared_ptr<const DesignResult> design(DesignContext& context) const override;

 private:
  double coordinate(const Context& context, int c) const;  // the c-th looked-up value
  const TableAxis& axis(int c) const { return two_d_ ? axes_[c] : axes_[0]; }
  int coordinates() const;
  double entry(const Context& context, int row, int column) const {
    return context.parameter(table_)[row * columns_ + column];
  }
  bool two_d_;
  bool vector_valued_ = false;  // 1-D with a vector per breakpoint
  std::vector<TableAxis> axes_;
  int table_ = -1;   // parameter index: the table, row-major, one row per (row) breakpoint
  int columns_ = 1;  // 1-D per element: 1
  std::vector<std::string> rows_from_;
};

void register_lookup_table(BlockRegistry& registry);

}  // namespace rigflow
