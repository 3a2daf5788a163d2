// From a result file to a Figure: which signals, one subplot or one per signal, labels,
// event markers. Shared by `rigflow plot`, `rigflow run --plot` and the scope block.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "framework/plot/figure.h"
#include "framework/plot/result_file.h"

namespace rigflow::plot {

struct SignalPlotOptions {
  // Names to draw: a column ("plant.x[1]") or a port ("plant.x": all its elements, one
  // signal). Empty: every port in the file.
  std::vector<std::string> signals;
  bool subplots = false;  // one subplot per signal, sharing the time axis
  std::string title;
  bool events = true;     // mark the events of the sidecar (if any)
};

// Throws UserError for a name the file does not have, listing the ones it has.
Figure signal_figure(const ResultData& data, const SignalPlotOptions& options);

// "1000x600" -> {1000, 600}; throws UserError otherwise.
std::pair<int, int> parse_size(const std::string& text);

// The default picture size for `subplots` stacked subplots.
std::pair<int, int> default_size(int subplots);

// Reads `results` and draws it to `picture` (size as given, or the default for 0 x 0).
void plot_results_file(const std::string& results, const std::string& picture, const SignalPlotOptions& options,
                       int width = 0, int height = 0);

}  // namespace rigflow::plot
