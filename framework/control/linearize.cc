#include "framework/control/linearize.h"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "framework/block_evaluator.h"
#include "framework/column_groups.h"
#include "framework/jacobian_pattern.h"

namespace rigflow::control {

namespace {

// The step for variable value v: central differences with one Richardson level have truncation
// error O(h^4) and rounding error O(eps / h); h = eps^(1/5) max(1, |v|) balances the two.
double step_for(double value) {
  const double h = std::pow(std::numeric_limits<double>::epsilon(), 0.2) * std::max(1.0, std::abs(value));
  // Make the step exactly representable relative to the value, so (v + h) - v == h.
  volatile double shifted = value + h;
  return shifted - value;
}

// d(function)/d(variables) at `point`: central differences at h and h/2, combined by
// Richardson extrapolation (4 D(h/2) - D(h)) / 3.
Eigen::MatrixXd jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& function,
                         const Eigen::VectorXd& point, Eigen::Index rows) {
  Eigen::MatrixXd J(rows, point.size());
  Eigen::VectorXd probe = point;
  for (Eigen::Index j = 0; j < point.size(); ++j) {
    const double h = step_for(point[j]);
    auto central = [&](double step) {
      probe[j] = point[j] + step;
      const Eigen::VectorXd plus = function(probe);
      probe[j] = point[j] - step;
      const Eigen::VectorXd minus = function(probe);
      probe[j] = point[j];
      return Eigen::VectorXd((plus - minus) / (2.0 * step));
    };
    const Eigen::VectorXd coarse = central(h), fine = central(0.5 * h);
    J.col(j) = (4.0 * fine - coarse) / 3.0;
  }
  return J;
}

// The same for the first `grouped` variables, perturbed a column group at a time (column
// groups of `rows_of_column`, framework/column_groups.h): entries outside a column's rows are
// structurally zero, so one pair of evaluations per group serves all of its columns. The
// remaining variables are differenced one by one.
Eigen::MatrixXd grouped_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& function,
                                 const Eigen::VectorXd& point, Eigen::Index rows,
                                 const std::vector<std::vector<int>>& rows_of_column, int row_offset) {
  const Eigen::Index grouped = static_cast<Eigen::Index>(rows_of_column.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, point.size());
  std::vector<std::vector<int>> own_rows(rows_of_column.size());
  for (size_t j = 0; j < rows_of_column.size(); ++j)
    for (int r : rows_of_column[j])
      if (r >= row_offset && r < row_offset + rows) own_rows[j].push_back(r - row_offset);
  std::vector<std::vector<int>> groups = group_columns(own_rows, static_cast<int>(rows));
  for (Eigen::Index j = grouped; j < point.size(); ++j) groups.push_back({static_cast<int>(j)});
  std::vector<std::vector<int>> all_rows(own_rows);
  for (Eigen::Index j = grouped; j < point.size(); ++j) {
    all_rows.emplace_back();
    for (Eigen::Index r = 0; r < rows; ++r) all_rows.back().push_back(static_cast<int>(r));
  }
  Eigen::VectorXd probe = point;
  for (const std::vector<int>& group : groups) {
    const auto central = [&](double scale) {
      for (int j : group) probe[j] = point[j] + scale * step_for(point[j]);
      const Eigen::VectorXd plus = function(probe);
      for (int j : group) probe[j] = point[j] - scale * step_for(point[j]);
      const Eigen::VectorXd minus = function(probe);
      for (int j : group) probe[j] = point[j];
      return Eigen::VectorXd(plus - minus);
    };
    const Eigen::VectorXd coarse = central(1.0), fine = central(0.5);
    for (int j : group) {
      const double h = step_for(point[j]);
      for (int r : all_rows[j]) J(r, j) = (4.0 * fine[r] / h - coarse[r] / (2.0 * h)) / 3.0;
    }
  }
  return J;
}

}  // namespace

LinearModel linearize_block(const Block& block, const Eigen::VectorXd& x0, const Eigen::VectorXd& u0) {
  BlockEvaluator evaluator(block);
  const Eigen::Index n = block.num_states(), m = evaluator.total_input_width(), p = evaluator.total_output_width();
  if (x0.size() != n)
    throw std::invalid_argument("linearize: block '" + block.name() + "' has " + std::to_string(n) +
                                " states, got " + std::to_string(x0.size()) + " values");
  if (u0.size() != m)
    throw std::invalid_argument("linearize: block '" + block.name() + "' has " + std::to_string(m) +
                                " inputs in total, got " + std::to_string(u0.size()) + " values");
  evaluator.set_state(x0);
  evaluator.set_inputs(u0);
  evaluator.update_modes();  // chosen at the operating point, then held

  // f and g as functions of the stacked variable z = [x; u].
  Eigen::VectorXd z(n + m);
  z << x0, u0;
  auto split = [&](const Eigen::VectorXd& point) {
    evaluator.set_state(point.head(n));
    evaluator.set_inputs(point.tail(m));
  };
  auto derivatives = [&](const Eigen::VectorXd& point) {
    split(point);
    return evaluator.derivatives();
  };
  auto outputs = [&](const Eigen::VectorXd& point) {
    split(point);
    return evaluator.outputs();
  };

  LinearModel model;
  model.x0 = x0;
  model.u0 = u0;
  model.y0 = outputs(z);
  const Eigen::MatrixXd F = jacobian(derivatives, z, n);
  const Eigen::MatrixXd G = jacobian(outputs, z, p);
  model.A = F.leftCols(n);
  model.B = F.rightCols(m);
  model.C = G.leftCols(n);
  model.D = G.rightCols(m);
  return model;
}

namespace {

struct SignalPoint {
  int block = -1;
  int offset = 0;  // into the signal buffer
  int width = 0;
};

// "block", "block.port" or "block.port[i]".
SignalPoint find_signal(const CompiledDiagram& compiled, const std::string& text) {
  const Diagram& diagram = compiled.diagram();
  std::string name = text, port, index_text;
  const size_t bracket = name.find('[');
  if (bracket != std::string::npos) {
    if (name.back() != ']') throw std::invalid_argument("'" + text + "': expected block.port[i]");
    index_text = name.substr(bracket + 1, name.size() - bracket - 2);
    name = name.substr(0, bracket);
  }
  // Block names may contain '/', not '.', so the last '.' separates the port.
  const size_t dot = name.rfind('.');
  if (dot != std::string::npos) {
    port = name.substr(dot + 1);
    name = name.substr(0, dot);
  }
  const int b = diagram.block_index(name);
  if (b < 0) throw std::invalid_argument("'" + text + "': no block called '" + name + "'");
  const Block& block = diagram.block(b);
  int p = 0;
  if (port.empty()) {
    if (block.outputs().size() != 1)
      throw std::invalid_argument("'" + text + "': block '" + name + "' has " + std::to_string(block.outputs().size()) +
                                  " outputs; name one as block.port");
  } else {
    p = block.output_index(port);
    if (p < 0) throw std::invalid_argument("'" + text + "': block '" + name + "' has no output '" + port + "'");
  }
  SignalPoint point{b, compiled.output_offset(b, p), block.outputs()[p].width};
  if (!index_text.empty()) {
    size_t used = 0;
    int index = -1;
    try {
      index = std::stoi(index_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != index_text.size() || index < 0 || index >= point.width)
      throw std::invalid_argument("'" + text + "': index must be an integer in [0, " + std::to_string(point.width) + ")");
    point.offset += index;
    point.width = 1;
  }
  return point;
}

}  // namespace

LinearModel linearize_diagram(const CompiledDiagram& compiled, const Eigen::VectorXd& x0,
                              const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                              double time) {
  const Diagram& diagram = compiled.diagram();
  const int n = compiled.num_states();
  if (x0.size() != n)
    throw std::invalid_argument("linearize: the diagram has " + std::to_string(n) + " continuous states, got " +
                                std::to_string(x0.size()) + " values");
  std::vector<SignalPoint> input_points, output_points;
  std::vector<std::vector<int>> perturbed_by_block(diagram.num_blocks());  // input indices per block
  int m = 0, p = 0;
  for (const auto& text : inputs) {
    input_points.push_back(find_signal(compiled, text));
    perturbed_by_block[input_points.back().block].push_back(static_cast<int>(input_points.size()) - 1);
    m += input_points.back().width;
  }
  for (const auto& text : outputs) {
    output_points.push_back(find_signal(compiled, text));
    p += output_points.back().width;
  }

  Workspace ws = compiled.make_workspace();
  ws.states = x0;
  // The operating point: outputs (discrete ones at their initial hit), modes settled.
  std::vector<unsigned char> all_hits(compiled.sample_times().size(), 1);
  compiled.calc_outputs_at_hits(ws, time, all_hits.data());
  compiled.settle_modes(ws, time);
  compiled.calc_outputs(ws, time);

  Eigen::VectorXd u0(m);
  for (int i = 0, k = 0; i < static_cast<int>(input_points.size()); ++i)
    for (int e = 0; e < input_points[i].width; ++e) u0[k++] = ws.signals[input_points[i].offset + e];

  // Evaluates the schedule by hand so a perturbation can be added right after a block computes
  // its output and before anything downstream reads it. Discrete blocks hold their outputs.
  const Eigen::VectorXd held_signals = ws.signals;
  std::vector<int> input_start(input_points.size());
  for (int i = 0, k = 0; i < static_cast<int>(input_points.size()); ++i) {
    input_start[i] = k;
    k += input_points[i].width;
  }
  // A block may recompute its outputs inside calc_derivatives (pid does, for its anti-windup),
  // overwriting a perturbed output: the perturbed values are put back before every block's
  // derivatives, and the outputs are read as the output pass left them (`evaluated`).
  Eigen::VectorXd evaluated;
  auto evaluate = [&](const Eigen::VectorXd& z) {
    ws.signals = held_signals;
    ws.states = z.head(n);
    ws.frame.time = time;
    const Eigen::VectorXd delta = z.tail(m) - u0;
    for (int b : compiled.evaluation_order()) {
      const Block& block = diagram.block(b);
      Context context(&ws.frame, &compiled.layout(b));
      if (block.sample_period() == 0.0) block.calc_outputs(context);
      for (int i : perturbed_by_block[b])
        for (int e = 0; e < input_points[i].width; ++e) ws.signals[input_points[i].offset + e] += delta[input_start[i] + e];
    }
    evaluated = ws.signals;
    for (int b : compiled.evaluation_order()) {
      const Block& block = diagram.block(b);
      if (block.num_states() == 0) continue;
      for (const SignalPoint& point : input_points)
        ws.signals.segment(point.offset, point.width) = evaluated.segment(point.offset, point.width);
      block.calc_derivatives(Context(&ws.frame, &compiled.layout(b)));
    }
  };
  auto derivatives = [&](const Eigen::VectorXd& z) {
    evaluate(z);
    return Eigen::VectorXd(ws.derivatives);
  };
  auto read_outputs = [&](const Eigen::VectorXd& z) {
    evaluate(z);
    Eigen::VectorXd y(p);
    for (int i = 0, k = 0; i < static_cast<int>(output_points.size()); ++i)
      for (int e = 0; e < output_points[i].width; ++e) y[k++] = evaluated[output_points[i].offset + e];
    return y;
  };

  Eigen::VectorXd z(n + m);
  z << x0, u0;
  LinearModel model;
  model.x0 = x0;
  model.u0 = u0;
  model.y0 = read_outputs(z);
  // The state columns by column groups of the diagram's pattern (framework/jacobian_pattern.h):
  // rows 0..n-1 are the derivatives, n.. the outputs read.
  const JacobianPattern pattern = diagram_jacobian_pattern(compiled);
  const std::vector<std::vector<int>> signal_states = signal_state_dependencies(compiled);
  std::vector<std::vector<int>> rows_of_column(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j)
    for (int q = pattern.column_starts[j]; q < pattern.column_starts[j + 1]; ++q)
      rows_of_column[j].push_back(pattern.row_indices[q]);
  for (int i = 0, k = 0; i < static_cast<int>(output_points.size()); ++i)
    for (int e = 0; e < output_points[i].width; ++e, ++k)
      for (int j : signal_states[output_points[i].offset + e]) rows_of_column[j].push_back(n + k);
  const Eigen::MatrixXd F = grouped_jacobian(derivatives, z, n, rows_of_column, 0);
  const Eigen::MatrixXd G = grouped_jacobian(read_outputs, z, p, rows_of_column, n);
  model.A = F.leftCols(n);
  model.B = F.rightCols(m);
  model.C = G.leftCols(n);
  model.D = G.rightCols(m);
  return model;
}

}  // namespace rigflow::control
