#include "framework/plot/signal_plot.h"

#include <algorithm>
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
      throw UserError("no signal '" + name + "' in " + data.path + did_you_mean(name, candidates) +
                      "; it has:" + available);
    }
    signals.push_back(std::move(s));
  }
  return signals;
}

std::string event_label(const ResultEvent& e) {
  return e.block + (e.direction > 0 ? " \u2191" : e.direction < 0 ? " \u2193" : "");
}

}  // namespace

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
    for (int i = 0; i < n; ++i)
      for (const auto& e : data.events) figure.axes(i).event(e.t, i == 0 ? event_label(e) : "");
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
  const ResultData data = read_results(results);
  const Figure figure = signal_figure(data, options);
  if (width <= 0 || height <= 0) std::tie(width, height) = default_size(figure.subplot_count());
  figure.save(picture, width, height);
}

}  // namespace rigflow::plot
