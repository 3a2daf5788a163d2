// From a result file to a Figure: which signals, one subplot or one per signal, labels,
// event markers. Shared by `rigflow plot`, `rigflow run --plot` and the scope block.
#pragma once

#include <optional>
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
  // Every event its own marker; otherwise they are shown sparingly (sparse_event_markers).
  bool all_events = false;
  // The time window drawn: rows with from <= x <= to (either end open when not given).
  std::optional<double> from, to;
};

// At most this many markers are drawn per axes unless all_events is set.
inline constexpr int kMaxEventMarkers = 12;

// Events a picture can show: runs of events closer than 1/50 of the window (about 20 px) are one
// marker, at the run's first event, labelled "block ↑" for one event and "block ×N" (or "N
// events", of several blocks) for a run; while there are more than kMaxEventMarkers runs, the
// spacing that joins them doubles. The events are sorted by time; `span` is the window's width.
std::vector<std::pair<double, std::string>> sparse_event_markers(const std::vector<ResultEvent>& events,
                                                                 double span);

// Only the rows and events with from <= x <= to. Throws UserError for from >= to or a window
// without any row, naming the file's span.
ResultData time_window(const ResultData& data, std::optional<double> from, std::optional<double> to);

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
