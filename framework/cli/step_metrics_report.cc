#include "framework/cli/step_metrics_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "framework/cli/commands.h"
#include "framework/control/step_metrics.h"
#include "framework/error.h"

namespace rigflow::cli {
namespace step_metrics_report_detail {

// The one element SIGNAL names, as a source of the built diagram.
SignalSource resolve(const Diagram& d, const std::string& option, const std::string& signal) {
  std::string name = signal, index;
  if (const size_t bracket = signal.find('['); bracket != std::string::npos) {
    if (signal.back() != ']') throw UserError(option + " " + signal + ": expected block.port[i]");
    name = signal.substr(0, bracket);
    index = signal.substr(bracket + 1, signal.size() - bracket - 2);
  }
  int b = d.block_index(name);
  std::string port;
  if (b < 0) {
    const size_t dot = name.rfind('.');
    const std::string block = dot == std::string::npos ? name : name.substr(0, dot);
    b = d.block_index(block);
    if (b < 0) {
      std::vector<std::string> names;
      for (int i = 0; i < d.num_blocks(); ++i) names.push_back(d.block(i).name());
      throw UserError(option + " " + signal + ": no block called '" + block + "'" + did_you_mean(block, names));
    }
    port = dot == std::string::npos ? "" : name.substr(dot + 1);
  }
  const auto& outputs = d.block(b).outputs();
  if (outputs.empty()) throw UserError(option + " " + signal + ": block '" + d.block(b).name() + "' has no output");
  int p = 0;
  if (port.empty()) {
    if (outputs.size() != 1)
      throw UserError(option + " " + signal + ": block '" + d.block(b).name() + "' has several outputs; name one");
  } else {
    std::vector<std::string> names;
    for (const auto& o : outputs) names.push_back(o.name);
    p = static_cast<int>(std::find(names.begin(), names.end(), port) - names.begin());
    if (p == static_cast<int>(names.size()))
      throw UserError(option + " " + signal + ": block '" + d.block(b).name() + "' has no output '" + port + "'" +
                      did_you_mean(port, names));
  }
  int element = 0;
  if (!index.empty()) {
    if (index.find_first_not_of("0123456789") != std::string::npos)
      throw UserError(option + " " + signal + ": the index must be digits");
    element = std::stoi(index);
  } else if (outputs[p].width != 1) {
    throw UserError(option + " " + signal + ": the signal has " + std::to_string(outputs[p].width) +
                    " elements; choose one, e.g. " + signal + "[0]");
  }
  if (element >= outputs[p].width)
    throw UserError(option + " " + signal + ": index " + std::to_string(element) + " past the port's " +
                    std::to_string(outputs[p].width) + " elements");
  return SignalSource{b, p, element, 1};
}

// The column of the element in the results: where the diagram logs it already, else a new one.
int append_logged(Diagram& d, const std::string& option, const std::string& signal) {
  const SignalSource source = resolve(d, option, signal);
  int column = 0;
  for (const auto& logged : d.logged()) {
    const SignalSource& s = logged.source;
    if (s.block == source.block && s.port == source.port && source.offset >= s.offset &&
        source.offset < s.offset + s.width)
      return column + source.offset - s.offset;
    column += s.width;
  }
  d.mutable_logged().push_back(LoggedSignal{signal, source, {}});
  return column;
}

std::string number(double value) {
  if (std::isnan(value)) return "none";
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

}  // namespace step_metrics_report_detail

MetricsColumns log_metrics_signals(Diagram& diagram, const MetricsRequest& request) {
  MetricsColumns columns;
  columns.signal = step_metrics_report_detail::append_logged(diagram, "--metrics", request.signal);
  if (!request.reference.empty())
    columns.reference = step_metrics_report_detail::append_logged(diagram, "--metrics-reference", request.reference);
  return columns;
}

void report_step_metrics(const ResultTable& table, const MetricsColumns& columns, const MetricsRequest& request,
                         std::ostream& text, std::string& json) {
  auto column = [&](int c) {
    std::vector<double> values(table.rows());
    for (int r = 0; r < table.rows(); ++r) values[r] = table.value(r, c);
    return values;
  };
  const std::vector<double>& t = table.times();
  const std::vector<double> y = column(columns.signal);
  const std::vector<double> r = columns.reference >= 0 ? column(columns.reference) : std::vector<double>{};
  double step_time = t.empty() ? 0.0 : t.front();
  std::string when = "the run's start";
  if (request.step_time) {
    step_time = *request.step_time, when = "--step-time";
  } else if (!r.empty()) {
    const auto change = control::first_change_time(t, r);
    if (!change)
      throw UserError("--metrics-reference " + request.reference +
                      ": the reference never changes, so "
                      "it holds no step; give --step-time");
    step_time = *change, when = "where " + request.reference + " changes";
  }
  control::StepMetricsOptions options;
  options.settling_band = request.settling_band;
  control::StepMetrics m;
  try {
    m = control::step_metrics(t, y, step_time, r, options);
  } catch (const std::invalid_argument& e) {
    throw UserError("--metrics " + request.signal + ": " + e.what());
  }
  text << "step metrics of " << request.signal << " (step at " << step_metrics_report_detail::number(m.step_time)
       << " s, " << when << "; from " << step_metrics_report_detail::number(m.initial_value) << " to "
       << step_metrics_report_detail::number(m.final_value) << ", the last sample):\n"
       << "  rise time (10-90 %): " << step_metrics_report_detail::number(m.rise_time) << " s\n"
       << "  settling time (" << step_metrics_report_detail::number(100 * request.settling_band)
       << " % band): " << step_metrics_report_detail::number(m.settling_time) << " s\n"
       << "  overshoot: " << step_metrics_report_detail::number(m.overshoot)
       << " %, undershoot: " << step_metrics_report_detail::number(m.undershoot) << " %\n"
       << "  peak: " << step_metrics_report_detail::number(m.peak) << " at "
       << step_metrics_report_detail::number(m.peak_time) << " s after the step\n"
       << "  settling min, max (from the rise on): " << step_metrics_report_detail::number(m.settling_min) << ", "
       << step_metrics_report_detail::number(m.settling_max) << "\n";
  if (m.steady_state_error)
    text << "  steady-state error (" << request.reference << " - " << request.signal
         << ", last sample): " << step_metrics_report_detail::number(*m.steady_state_error) << "\n";
  json = "{\"signal\": " + json_string(request.signal) + ", \"step_time\": " + json_number(m.step_time) +
         ", \"initial_value\": " + json_number(m.initial_value) + ", \"final_value\": " + json_number(m.final_value) +
         ", \"rise_time\": " + json_number(m.rise_time) + ", \"settling_time\": " + json_number(m.settling_time) +
         ", \"settling_band\": " + json_number(request.settling_band) + ", \"overshoot\": " + json_number(m.overshoot) +
         ", \"undershoot\": " + json_number(m.undershoot) + ", \"peak\": " + json_number(m.peak) +
         ", \"peak_time\": " + json_number(m.peak_time) + ", \"settling_min\": " + json_number(m.settling_min) +
         ", \"settling_max\": " + json_number(m.settling_max) + ", \"steady_state_error\": " +
         (m.steady_state_error ? json_number(*m.steady_state_error) : std::string("null")) + "}";
}

}  // namespace rigflow::cli
