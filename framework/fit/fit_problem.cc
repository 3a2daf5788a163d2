#include "framework/fit/fit_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "framework/block_evaluator.h"
#include "framework/error.h"

namespace rigflow::fit {

namespace {

// The offset of each port in the stacked inputs or outputs.
std::vector<int> stacked_port_offsets(const std::vector<PortDeclaration>& ports) {
  std::vector<int> offsets;
  int offset = 0;
  for (const auto& port : ports) {
    offsets.push_back(offset);
    offset += port.width;
  }
  return offsets;
}

// --delay in whole rows of `data` (its mean spacing).
int delay_in_rows(const FitData& data, double delay) {
  if (!(delay > 0) || data.rows() < 2) return 0;
  return static_cast<int>(std::lround(delay * (data.rows() - 1) / std::max(1e-300, data.time.back() - data.time.front())));
}

constexpr double kDiverged = 1e6;  // the weighted residual of a model value that is not finite

}  // namespace

FitProblem::FitProblem(const ModelBlock& model, std::vector<FitParameter> parameters,
                       std::vector<Experiment> experiments, FitSettings settings)
    : model_(model), parameters_(std::move(parameters)), experiments_(std::move(experiments)), settings_(settings) {
  for (const auto& p : parameters_) {
    double scale = std::abs(p.start);
    if (!(scale > 0)) scale = std::isfinite(p.upper - p.lower) ? (p.upper - p.lower) / 10 : 1.0;
    scales_.push_back(scale);
  }
  num_unknowns_ = num_parameters();
  const int n = model_.nominal().num_states();
  for (std::size_t e = 0; e < experiments_.size(); ++e) {
    const Experiment& x = experiments_[e];
    std::vector<bool> measured(n, false);
    for (const auto& o : x.outputs)
      if (o.state >= 0) measured[o.state] = true;
    const bool all_measured = n > 0 && std::all_of(measured.begin(), measured.end(), [](bool m) { return m; });
    if (settings_.segment > 0 && !all_measured) {
      std::string missing;
      for (int i = 0; i < n; ++i)
        if (!measured[i]) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
      throw UserError("--segment needs every state of '" + model_.name() + "' measured, to start each segment from; " +
                      (n == 0 ? "it has no state" : "no compared output equals state(s) " + missing));
    }
    const int rows = x.data->rows();
    delay_rows_.push_back(delay_in_rows(*x.data, settings_.delay));
    // The first rows' inputs were logged before the log began: they are not fitted.
    const int unknown_inputs = delay_rows_.back();
    if (rows - unknown_inputs < 3)
      throw UserError("--delay " + std::to_string(settings_.delay) + " s is " + std::to_string(unknown_inputs) +
                      " rows, and the log " + x.data->path + " has only " + std::to_string(rows) + ": nothing is left to fit");
    int per_segment = rows;
    if (settings_.segment > 0) {
      const double dt = (x.data->time.back() - x.data->time.front()) / std::max(1, rows - 1);
      per_segment = std::max(3, static_cast<int>(std::lround(settings_.segment / dt)) + 1);
    }
    // Pieces between the breaks (stalls) each get their own segments: a segment's model cannot
    // cross a stretch of unknown length. Without measured states a segment cannot start from
    // the data, and the breaks are not honoured.
    std::vector<int> starts = {unknown_inputs};
    std::vector<int> breaks = x.breaks;
    for (const int r : x.assumed_inputs) breaks.push_back(r + unknown_inputs + 1);
    std::sort(breaks.begin(), breaks.end());
    if (all_measured)
      for (const int b : breaks)
        if (b > starts.back() && b < rows) starts.push_back(b);
    starts.push_back(rows);
    for (std::size_t p = 0; p + 1 < starts.size(); ++p)
      if (starts[p + 1] - starts[p] >= 3) add_segments(static_cast<int>(e), starts[p], starts[p + 1], per_segment, all_measured);
  }
  weights_.resize(experiments_.size());
  for (std::size_t e = 0; e < experiments_.size(); ++e) weights_[e].assign(experiments_[e].outputs.size(), 1.0);
}

void FitProblem::add_segments(int e, int first_row, int end_row, int per_segment, bool states_estimated) {
  const Experiment& x = experiments_[e];
  const int n = model_.nominal().num_states();
  for (int first = first_row; first < end_row;) {
    int last = std::min(end_row - 1, first + per_segment - 1);
    if (end_row - 1 - last < per_segment / 2) last = end_row - 1;  // no short tail
    Segment s{e, first, last, num_residuals_, states_estimated ? num_unknowns_ : -1};
    if (states_estimated) num_unknowns_ += n;
    num_residuals_ += ((last - first) / settings_.decimate + 1) * static_cast<int>(x.outputs.size());
    for (int row = first; row <= last && !x.compared.empty(); row += settings_.decimate)
      if (!x.compared[row]) num_ignored_ += static_cast<int>(x.outputs.size());
    segments_.push_back(s);
    first = last + 1;
  }
}

Eigen::VectorXd FitProblem::start() const {
  Eigen::VectorXd z(num_unknowns_);
  for (int i = 0; i < num_parameters(); ++i) z[i] = parameters_[i].start / scales_[i];
  for (const Segment& s : segments_) {
    if (s.state_offset < 0) continue;
    const Experiment& x = experiments_[s.experiment];
    for (const auto& o : x.outputs)
      if (o.state >= 0) z[s.state_offset + o.state] = x.data->columns[o.column][s.first];
  }
  return z;
}

Eigen::VectorXd FitProblem::values(const Eigen::VectorXd& z) const {
  Eigen::VectorXd v(num_parameters());
  for (int i = 0; i < num_parameters(); ++i)
    v[i] = std::clamp(z[i] * scales_[i], parameters_[i].lower, parameters_[i].upper);
  return v;
}

Eigen::VectorXd FitProblem::clamped(const Eigen::VectorXd& z) const {
  Eigen::VectorXd out = z;
  const Eigen::VectorXd v = values(z);
  for (int i = 0; i < num_parameters(); ++i) out[i] = v[i] / scales_[i];
  return out;
}

void FitProblem::simulate(const Block& block, const Segment& s, const Eigen::VectorXd& z, double* r) const {
  const Experiment& x = experiments_[s.experiment];
  const FitData& data = *x.data;
  BlockEvaluator ev(block);
  const std::vector<int> in_offsets = stacked_port_offsets(block.inputs()), out_offsets = stacked_port_offsets(block.outputs());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(ev.total_input_width());
  const int delay_rows = delay_rows_[s.experiment];
  const auto set_inputs = [&](int at, double fraction) {
    const int row = std::max(0, at - delay_rows);  // never below 0: segments start at delay_rows
    for (const auto& in : x.inputs) {
      const auto& column = data.columns[in.column];
      double value = column[row];
      if (fraction > 0 && row + 1 < data.rows()) value += fraction * (column[row + 1] - value);
      u[in_offsets[in.target.port] + in.target.element] = value;
    }
    ev.set_inputs(u);
  };
  Eigen::VectorXd state = s.state_offset >= 0 ? Eigen::VectorXd(z.segment(s.state_offset, block.num_states()))
                                              : model_.initial_state();
  int k = 0;
  for (int row = s.first; row <= s.last; ++row) {
    if (row > s.first) {  // RK4 from the row before to this one
      const double t0 = data.time[row - 1], span = data.time[row] - t0;
      const int steps = std::max(1, static_cast<int>(std::ceil(span / settings_.max_step - 1e-9)));
      const double h = span / steps;
      const auto f = [&](double t, const Eigen::VectorXd& xs) {
        ev.set_time(t);
        set_inputs(row - 1, x.hold ? 0.0 : (t - t0) / span);
        ev.set_state(xs);
        return Eigen::VectorXd(ev.derivatives());
      };
      for (int i = 0; i < steps; ++i) {
        const double t = t0 + i * h;
        const Eigen::VectorXd k1 = f(t, state), k2 = f(t + h / 2, state + h / 2 * k1),
                              k3 = f(t + h / 2, state + h / 2 * k2), k4 = f(t + h, state + h * k3);
        state += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
    }
    if ((row - s.first) % settings_.decimate != 0) continue;
    ev.set_time(data.time[row]);
    set_inputs(row, 0.0);
    ev.set_state(state);
    const Eigen::VectorXd y = ev.outputs();
    if (!x.compared.empty() && !x.compared[row]) {
      for (std::size_t o = 0; o < x.outputs.size(); ++o) r[k++] = 0.0;
      continue;
    }
    for (std::size_t o = 0; o < x.outputs.size(); ++o) {
      const OutputChannel& c = x.outputs[o];
      const double model = y[out_offsets[c.source.port] + c.source.element];
      const double residual = weights_[s.experiment][o] * (model - data.columns[c.column][row]);
      r[k++] = std::isfinite(residual) ? residual : kDiverged;
    }
  }
}

void FitProblem::residuals(const Eigen::VectorXd& z, Eigen::VectorXd& r) const {
  r.resize(num_residuals_);
  std::unique_ptr<Block> block;
  try {
    block = model_.make(parameters_, values(z));
  } catch (const UserError&) {  // the block refuses these values (a negative damping): a bad step
    r.setConstant(kDiverged);
    return;
  }
  for (const Segment& s : segments_) simulate(*block, s, z, r.data() + s.residual_offset);
}

bool FitProblem::valid(const Eigen::VectorXd& z) const {
  const Eigen::VectorXd v = values(z);
  for (int i = 0; i < num_parameters(); ++i)
    if (v[i] != z[i] * scales_[i]) return false;  // outside the bounds
  try {
    model_.make(parameters_, v);
  } catch (const UserError&) {
    return false;
  }
  return true;
}

void FitProblem::jacobian(const Eigen::VectorXd& unclamped, Eigen::MatrixXd& J) const {
  const Eigen::VectorXd z = clamped(unclamped);
  J.setZero(num_residuals_, num_unknowns_);
  Eigen::VectorXd plus, minus;
  for (int i = 0; i < num_parameters(); ++i) {
    // Central differences; one-sided where a bound or the block refuses the value on one side.
    const double h = 1e-5 * std::max(1.0, std::abs(z[i]));
    Eigen::VectorXd zp = z, zm = z;
    zp[i] += h;
    zm[i] -= h;
    if (!valid(zm)) zm = z;
    else if (!valid(zp)) zp = z;
    residuals(zp, plus);
    residuals(zm, minus);
    J.col(i) = (plus - minus) / (zp[i] - zm[i]);
  }
  const auto block = model_.make(parameters_, values(z));
  for (const Segment& s : segments_) {
    if (s.state_offset < 0) continue;
    const int rows = ((s.last - s.first) / settings_.decimate + 1) * static_cast<int>(experiments_[s.experiment].outputs.size());
    Eigen::VectorXd p(rows), m(rows);
    for (int j = 0; j < block->num_states(); ++j) {
      const int u = s.state_offset + j;
      const double h = 1e-6 * std::max(1.0, std::abs(z[u]));
      Eigen::VectorXd zp = z, zm = z;
      zp[u] += h;
      zm[u] -= h;
      simulate(*block, s, zp, p.data());
      simulate(*block, s, zm, m.data());
      J.col(u).segment(s.residual_offset, rows) = (p - m) / (2 * h);
    }
  }
}

std::vector<std::vector<double>> FitProblem::rms(const Eigen::VectorXd& z) const {
  Eigen::VectorXd r;
  residuals(z, r);
  std::vector<std::vector<double>> sums(experiments_.size()), counts(experiments_.size());
  for (std::size_t e = 0; e < experiments_.size(); ++e) {
    sums[e].assign(experiments_[e].outputs.size(), 0.0);
    counts[e].assign(experiments_[e].outputs.size(), 0.0);
  }
  for (const Segment& s : segments_) {
    const std::size_t outputs = experiments_[s.experiment].outputs.size();
    const int rows = (s.last - s.first) / settings_.decimate + 1;
    const auto& compared = experiments_[s.experiment].compared;
    for (int k = 0; k < rows; ++k)
      for (std::size_t o = 0; o < outputs && (compared.empty() || compared[s.first + k * settings_.decimate]); ++o) {
        const double value = r[s.residual_offset + k * static_cast<int>(outputs) + static_cast<int>(o)] / weights_[s.experiment][o];
        sums[s.experiment][o] += value * value;
        counts[s.experiment][o] += 1;
      }
  }
  for (std::size_t e = 0; e < experiments_.size(); ++e)
    for (std::size_t o = 0; o < sums[e].size(); ++o) sums[e][o] = std::sqrt(sums[e][o] / std::max(1.0, counts[e][o]));
  return sums;
}

std::vector<Eigen::MatrixXd> FitProblem::modelled(const Eigen::VectorXd& z) const {
  Eigen::VectorXd r;
  residuals(z, r);
  std::vector<Eigen::MatrixXd> out;
  for (const Experiment& x : experiments_)
    out.push_back(Eigen::MatrixXd::Constant(x.data->rows(), static_cast<int>(x.outputs.size()),
                                            std::numeric_limits<double>::quiet_NaN()));
  for (const Segment& s : segments_) {
    const Experiment& x = experiments_[s.experiment];
    const int outputs = static_cast<int>(x.outputs.size());
    for (int k = 0, row = s.first; row <= s.last; ++k, row += settings_.decimate) {
      if (!x.compared.empty() && !x.compared[row]) continue;
      for (int o = 0; o < outputs; ++o)  // residual = weight (model - data)
        out[s.experiment](row, o) = x.data->columns[x.outputs[o].column][row] +
                                    r[s.residual_offset + k * outputs + o] / weights_[s.experiment][o];
    }
  }
  return out;
}

void FitProblem::set_weights(const std::vector<std::vector<double>>& rms) {
  for (std::size_t e = 0; e < experiments_.size(); ++e)
    for (std::size_t o = 0; o < weights_[e].size(); ++o) weights_[e][o] = rms[e][o] > 0 ? 1.0 / rms[e][o] : 1.0;
}

}  // namespace rigflow::fit
