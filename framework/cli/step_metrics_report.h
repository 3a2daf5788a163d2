// rigflow run --metrics SIGNAL [--metrics-reference SIGNAL] [--settling-band F] [--step-time T]:
// the step metrics of a signal of the run (framework/control/step_metrics.h), in text and JSON.
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "framework/diagram.h"
#include "framework/simulator.h"

namespace rigflow::cli {

struct MetricsRequest {
  std::string signal;     // "block", "block.port" or "block.port[i]": one element
  std::string reference;  // "" for none
  double settling_band = 0.02;
  std::optional<double> step_time;  // default: the reference's first change, else t_start
};

// The columns of the run's table the metrics read (-1: none).
struct MetricsColumns {
  int signal = -1, reference = -1;
};

// Adds the request's signals to the diagram's log, after what it logs already. UserError for an
// unknown block or port (with a did-you-mean), or a signal of more than one element.
MetricsColumns log_metrics_signals(Diagram& diagram, const MetricsRequest& request);

// The metrics of the run's table as text lines, and as the JSON object `json` (without a key).
// UserError when the signal holds no step to measure.
void report_step_metrics(const ResultTable& table, const MetricsColumns& columns, const MetricsRequest& request,
                         std::ostream& text, std::string& json);

}  // namespace rigflow::cli
