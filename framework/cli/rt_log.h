// The log of `rigflow rt --log` as `rigflow replay` reads it. The file is CSV with comment
// lines first that say how the run was made (what a replay needs besides the rows):
//   # rigflow-rt-log: 1
//   # diagram: /abs/path/diagram.yaml
//   # rig: /abs/path/rig.yaml
//   # period: 0.001          (%.17g: the exact double)
// then the header and one row per computed tick, every value printed with %.17g so it reads
// back as the very same double.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace rigflow::cli {

// The comment lines `rigflow rt` writes before the header.
std::vector<std::string> replay_preamble(const std::string& diagram, const std::string& rig, double period);

struct RtLog {
  std::string path;
  std::map<std::string, std::string> meta;  // from the comment lines
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int first_row_line = 0;  // file line of rows[0], for messages
  int column(const std::string& name) const;  // -1 if absent
};

// Reads a log; a malformed one is a UserError at FILE:LINE:COL.
RtLog read_rt_log(const std::string& path);

}  // namespace rigflow::cli
