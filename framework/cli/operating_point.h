// Shared by `rigflow trim` and `rigflow linearize`: loading a diagram, finding one block, its
// values at the diagram's initial instant, and trimming it with --fix values.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/compiled_diagram.h"
#include "framework/control/trim.h"

namespace rigflow::cli {

struct LoadedDiagram {
  std::shared_ptr<const Scope> scope;  // the diagram's parameters, for --fix expressions
  std::unique_ptr<CompiledDiagram> compiled;
};
// With the overlays applied (framework/overlay.h).
LoadedDiagram load_for_analysis(const std::string& file, const std::vector<std::string>& overlays = {});

// Index of block `name` or a UserError (with a did-you-mean).
int find_block(const CompiledDiagram& compiled, const std::string& name);

// The block's stacked inputs as the diagram computes them at t_start from the initial state.
Eigen::VectorXd initial_inputs(const CompiledDiagram& compiled, int block);

// "NAME=VALUE" with VALUE an expression with units over the diagram's parameters, in SI.
std::vector<std::pair<std::string, double>> parse_fixes(const std::vector<std::string>& fixes, const Scope& scope);

// trim_block from the block's initial state and initial inputs; errors become UserErrors.
control::TrimResult trim_in_diagram(const CompiledDiagram& compiled, int block,
                                    const std::vector<std::pair<std::string, double>>& fixed);

// "port" for a width-1 port, "port[i]" otherwise, for every stacked input / output element.
std::vector<std::string> input_labels(const Block& block);
std::vector<std::string> output_labels(const Block& block);

// JSON helpers: [1, 2] and [[1, 2], [3, 4]] and ["a", "b"].
std::string json_vector(const Eigen::VectorXd& values);
std::string json_matrix(const Eigen::MatrixXd& values);
std::string json_strings(const std::vector<std::string>& values);

}  // namespace rigflow::cli
