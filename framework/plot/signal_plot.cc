#include "framework/plot/signal_plot.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>

#include "framework/error.h"

namespace rigflow::plot {

namespace {

// "plant.x[3]" -> "plant.x"; a label without an index is its own port.
std::string port_of(const std::string& label) {
  const size_t bracket = label.rfind('[');
  return (bracket != std::string::npos && !label.empty() && label.back() == ']') ? label.substr(0, bracket) : label;
}

struct Signal {
  std::string name;
  std::vector<int> columns;
};

std::vector<std::string> ports_in_order(const ResultData& data) {
  std::vector<std::string> ports;
  for (const auto& label : data.labels)
    if (ports.empty() || ports.back() != port_of(label)) ports.push_back(port_of(label));
  return ports;
}

// The ports a name probably meant: 'theta' for the block theta's ports (theta.out) or a port
// named theta (plant.theta); otherwise the closest spelling (did_you_mean).
std::string suggestion(const std::string& name, const std::vector<std::string>& ports,
                       const std::vector<std::string>& candidates) {
  std::vector<std::string> close;
  for (const auto& p : ports) {
    const size_t dot = p.find('.');
    const bool block_named = dot != std::string::npos && p.compare(0, dot, name) == 0 && dot == name.size();
    const bool port_named = p.size() > name.size() && p.compare(p.size() - name.size(), name.size(), name) == 0 &&
                            p[p.size() - name.size() - 1] == '.';
    if (block_named || port_named) close.push_back(p);
  }
  if (close.empty()) return did_you_mean(name, candidates);
  constexpr size_t kShown = 4;
  const size_t shown = std::min(close.size(), kShown);
  std::string text = " (did you mean '" + close[0] + "'";
  for (size_t i = 1; i < shown; ++i)
    text += (i + 1 == shown && close.size() <= kShown ? " or '" : ", '") + close[i] + "'";
  if (close.size() > kShown) text += ", ...";
  return text + "?)";
}

std::vector<Signal> select(const ResultData& data, const std::vector<std::string>& names) {
  const std::vector<std::string> wanted = names.empty() ? ports_in_order(data) : names;
  std::vector<Signal> signals;
  for (const auto& name : wanted) {
    Signal s{name, {}};
    if (const int c = data.column(name); c >= 0) {
      s.columns.push_back(c);
    } else {
      for (size_t i = 0; i < data.labels.size(); ++i)
        if (port_of(data.labels[i]) == name) s.columns.push_back(static_cast<int>(i));
    }
    if (s.columns.empty()) {
      std::vector<std::string> candidates = data.labels;
      const auto ports = ports_in_order(data);
      candidates.insert(candidates.end(), ports.begin(), ports.end());
      std::string available;
      for (const auto& p : ports) {
        int n = 0;
        for (const auto& label : data.labels) n += port_of(label) == p ? 1 : 0;
        available += "\n  " + p + (n > 1 ? "[0.." + std::to_string(n - 1) + "]" : "");
      }
      throw UserError("no signal '" + name + "' in " + data.path + suggestion(name, ports, candidates) +
                      "; it has:" + available);
    }
    signals.push_back(std::move(s));
  }
  return signals;
}

std::string event_label(const ResultEvent& e) {
  return e.block + (e.direction > 0 ? " \u2191" : e.direction < 0 ? " \u2193" : "");
}

// "y ↑" for one event, "y ×5" for a run of one block's, "7 events" for a run of several.
std::string run_label(const std::vector<ResultEvent>& events, size_t first, size_t last) {
  if (first == last) return event_label(events[first]);
  bool one_block = true;
  for (size_t k = first; k <= last; ++k) one_block = one_block && events[k].block == events[first].block;
  const std::string count = std::to_string(last - first + 1);
  return one_block ? events[first].block + " \u00D7" + count : count + " events";
}

// Runs of events whose neighbours are at most `gap` apart, as [first, last] indices.
std::vector<std::pair<size_t, size_t>> event_runs(const std::vector<ResultEvent>& events, double gap) {
  std::vector<std::pair<size_t, size_t>> runs;
  for (size_t k = 0; k < events.size(); ++k) {
    if (!runs.empty() && events[k].t - events[k - 1].t <= gap) {
      runs.back().second = k;
    } else {
      runs.emplace_back(k, k);
    }
  }
  return runs;
}

}  // namespace

std::vector<std::pair<double, std::string>> sparse_event_markers(const std::vector<ResultEvent>& unsorted,
                                                                 double span) {
  std::vector<ResultEvent> events = unsorted;
  std::stable_sort(events.begin(), events.end(), [](const ResultEvent& a, const ResultEvent& b) { return a.t < b.t; });
  double gap = span > 0 ? span / 50 : 0;
  std::vector<std::pair<size_t, size_t>> runs = event_runs(events, gap);
  // Doubling the spacing joins neighbours; a zero span (one row) joins everything at once.
  while (static_cast<int>(runs.size()) > kMaxEventMarkers)
    runs = event_runs(events, gap = gap > 0 ? 2 * gap : std::numeric_limits<double>::infinity());
  std::vector<std::pair<double, std::string>> markers;
  for (const auto& [first, last] : runs) markers.emplace_back(events[first].t, run_label(events, first, last));
  return markers;
}

ResultData time_window(const ResultData& data, std::optional<double> from, std::optional<double> to) {
  if (!from && !to) return data;
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return std::string(text);
  };
  if (from && to && !(*from < *to))
    throw UserError("--from " + number(*from) + " --to " + number(*to) + ": the window must start before it ends");
  const double lo = from.value_or(-std::numeric_limits<double>::infinity());
  const double hi = to.value_or(std::numeric_limits<double>::infinity());
  ResultData window = data;
  window.x.clear();
  for (auto& column : window.columns) column.clear();
  for (size_t row = 0; row < data.x.size(); ++row) {
    if (data.x[row] < lo || data.x[row] > hi) continue;
    window.x.push_back(data.x[row]);
    for (size_t c = 0; c < data.columns.size(); ++c) window.columns[c].push_back(data.columns[c][row]);
  }
  if (window.x.empty()) {
    const std::string spans = data.x.empty() ? "no rows" : "rows from " + number(data.x.front()) + " to " +
                                                                number(data.x.back());
    throw UserError("no rows of " + data.path + " in the window" + (from ? " --from " + number(*from) : "") +
                    (to ? " --to " + number(*to) : "") + "; it has " + spans);
  }
  window.events.clear();
  for (const auto& e : data.events)
    if (e.t >= lo && e.t <= hi) window.events.push_back(e);
  return window;
}

// The unit all of `columns` share, or "" (none, or mixed).
std::string common_unit(const ResultData& data, const std::vector<int>& columns) {
  std::string unit;
  for (size_t k = 0; k < columns.size(); ++k) {
    const std::string u = static_cast<size_t>(columns[k]) < data.units.size() ? data.units[columns[k]] : "";
    if (u.empty() || (k > 0 && u != unit)) return "";
    unit = u;
  }
  return unit;
}

std::string with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

Figure signal_figure(const ResultData& data, const SignalPlotOptions& options) {
  const auto signals = select(data, options.signals);
  const int n = options.subplots ? static_cast<int>(signals.size()) : 1;
  Figure figure(n);
  figure.title(options.title);
  const std::string x_label = data.x_label == "t" ? "time [s]" : data.x_label;
  // per axes: which signals it holds
  std::vector<std::vector<const Signal*>> held(n);
  for (size_t k = 0; k < signals.size(); ++k) held[options.subplots ? k : 0].push_back(&signals[k]);
  for (int i = 0; i < n; ++i) {
    Axes& axes = figure.axes(i);
    std::vector<int> all;
    for (const Signal* s : held[i]) all.insert(all.end(), s->columns.begin(), s->columns.end());
    const std::string unit = common_unit(data, all);
    for (const Signal* s : held[i])
      for (int c : s->columns)  // a legend names the unit only when the axes has no single one
        axes.line(unit.empty() ? with_unit(data.labels[c], common_unit(data, {c})) : data.labels[c], data.x,
                  data.columns[c]);
    if (held[i].size() == 1) {
      axes.y_label(with_unit(held[i][0]->name, unit));
      if (held[i][0]->columns.size() == 1) axes.legend(false);
    } else if (!unit.empty()) {
      axes.y_label("[" + unit + "]");
    }
  }
  figure.axes(n - 1).x_label(x_label);
  if (options.events) {
    std::vector<std::pair<double, std::string>> markers;
    if (options.all_events) {
      for (const auto& e : data.events) markers.emplace_back(e.t, event_label(e));
    } else if (!data.x.empty()) {
      markers = sparse_event_markers(data.events, data.x.back() - data.x.front());
    }
    for (int i = 0; i < n; ++i)
      for (const auto& [t, label] : markers) figure.axes(i).event(t, i == 0 ? label : "");
  }
  return figure;
}

std::pair<int, int> parse_size(const std::string& text) {
  const size_t x = text.find('x');
  try {
    size_t used_w = 0, used_h = 0;
    if (x == std::string::npos) throw std::invalid_argument("no x");
    const int w = std::stoi(text.substr(0, x), &used_w);
    const int h = std::stoi(text.substr(x + 1), &used_h);
    if (used_w != x || used_h != text.size() - x - 1) throw std::invalid_argument("trailing");
    return {w, h};
  } catch (const std::exception&) {
    throw UserError("--size " + text + ": expected WIDTHxHEIGHT in pixels, e.g. 1000x600");
  }
}

std::pair<int, int> default_size(int subplots) {
  return {1000, std::clamp(180 + 210 * subplots, 600, 2400)};
}

void plot_results_file(const std::string& results, const std::string& picture, const SignalPlotOptions& options,
                       int width, int height) {
  const ResultData data = time_window(read_results(results), options.from, options.to);
  const Figure figure = signal_figure(data, options);
  if (width <= 0 || height <= 0) std::tie(width, height) = default_size(figure.subplot_count());
  figure.save(picture, width, height);
}

}  // namespace rigflow::plot
