// The data a fit compares against: a CSV file of named columns with a time column `t`, either a
// results file of `rigflow run` or a log of `rigflow rt --log` (whose `# key: value` lines name
// its diagram, rig and period; framework/cli/rt_log.h). Every cell is kept with its file line
// and column, so a refused value is placed at FILE:LINE:COL.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace rigflow::fit {

struct FitData {
  std::string path;
  std::map<std::string, std::string> meta;  // the `# key: value` lines before the header
  std::map<std::string, int> meta_lines;    // the line of each of them
  std::vector<std::string> names;           // the header
  int header_line = 1;
  std::vector<double> time;                 // column `t`
  std::vector<std::vector<double>> columns; // one per name, in file order
  std::vector<int> lines;                   // the file line of each row
  struct Bad {
    int row, column, line, file_column;
  };
  std::vector<Bad> non_finite;  // every cell that is NaN or infinite

  bool is_rt_log() const { return meta.count("rigflow-rt-log") > 0; }
  int column(const std::string& name) const;  // -1 if none
  // The column `name`, or a UserError at the header naming it and what needs it.
  int required_column(const std::string& name, const std::string& needed_for) const;
  int rows() const { return static_cast<int>(time.size()); }
};

// Reads a CSV file; a malformed one is a UserError at FILE:LINE:COL. Requires a column `t`
// that increases from row to row.
FitData read_fit_data(const std::string& path);

// Refuses the rows with a non-finite value in any of `columns` (indices into data.names), with
// the first one's place and the lines of all of them.
void check_finite(const FitData& data, const std::vector<int>& columns);

}  // namespace rigflow::fit
