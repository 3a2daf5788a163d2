// The poles, transmission zeros and stability verdict of a linear model as `rigflow linearize`
// prints them, in text and as JSON keys (framework/control/poles_zeros.h, docs/control.md).
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <string>

namespace rigflow::cli {

struct ModelMatrices {
  const Eigen::MatrixXd &A, &B, &C, &D;
  double sample_period = 0;  // 0: continuous
};

// "poles: ..." table, the zeros (or why there are none) and the verdict line.
void print_pole_report(std::ostream& out, const ModelMatrices& model);

// `, "<prefix>poles": [[re, im], ...], "<prefix>damping": [...], "<prefix>natural_frequency",
// "<prefix>time_constant", "<prefix>zeros" (null with "<prefix>zeros_note" for a non-square
// model), "<prefix>stability": "stable"|"marginal"|"unstable", "<prefix>verdict",
// "<prefix>unstable_poles"`, each after a comma, to append to a JSON object.
std::string pole_report_json(const ModelMatrices& model, const std::string& prefix = "");

}  // namespace rigflow::cli
