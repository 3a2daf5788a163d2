// The residuals of a fit: the model block (fit_model.h) simulated over each segment of each
// experiment, driven by the logged inputs, minus the logged outputs, weighted per signal.
//
// Unknowns: the fitted parameters, scaled by their start values (so each starts near 1), then,
// for every segment whose initial state is estimated, that state (it starts at the logged
// values). The model is integrated by classical RK4 between the logged rows, with at most
// `max_step` per step; an input is held over each row's interval (`hold`, what a sampled
// controller's command does) or interpolated linearly between rows.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "framework/fit/fit_data.h"
#include "framework/fit/fit_model.h"

namespace rigflow::fit {

struct InputChannel {
  PortElement target;
  int column;  // into the data's columns
};

struct OutputChannel {
  PortElement source;
  int column;
  int state = -1;  // the state this output equals, -1 none
};

struct Experiment {
  const FitData* data = nullptr;
  std::vector<InputChannel> inputs;
  std::vector<OutputChannel> outputs;
  bool hold = true;
  // Per row: 0 where the outputs were not measured (an rt log's frame the host never read,
  // rig_clock.h); empty: every row is compared.
  std::vector<char> compared;
  // Rows where a new segment must start (after a stall, rig_clock.h), in increasing order.
  std::vector<int> breaks;
  // Rows whose inputs are assumed, not known (rig_clock.h): a new segment starts where such a
  // row's input begins to act (delay rows + 1 later), so no compared row depends on it.
  std::vector<int> assumed_inputs;
};

struct FitSettings {
  double segment = 0;    // s; 0: one segment per experiment
  double max_step = 1e-3;  // s, RK4
  int decimate = 1;      // compare every n-th row
  // s: an input logged at row k acts from row k + delay / dt on (a link's delay); the first
  // delay / dt rows, whose inputs were logged before the log began, are not fitted
  double delay = 0;
};

class FitProblem {
 public:
  // Throws a UserError when segments are asked for but the state is not measured.
  FitProblem(const ModelBlock& model, std::vector<FitParameter> parameters, std::vector<Experiment> experiments,
             FitSettings settings);

  int num_parameters() const { return static_cast<int>(parameters_.size()); }
  int num_unknowns() const { return num_unknowns_; }
  int num_residuals() const { return num_residuals_; }
  // The residuals of rows that are compared (the others are 0): what the degrees of freedom count.
  int num_compared_residuals() const { return num_residuals_ - num_ignored_; }
  int num_segments() const { return static_cast<int>(segments_.size()); }
  bool states_estimated() const { return num_unknowns_ > num_parameters(); }
  const std::vector<FitParameter>& parameters() const { return parameters_; }
  const std::vector<Experiment>& experiments() const { return experiments_; }

  Eigen::VectorXd start() const;
  // The physical parameter values of unknowns `z`, within their bounds.
  Eigen::VectorXd values(const Eigen::VectorXd& z) const;
  // z with its parameters moved into their bounds (LM's iterates may leave them; the model sees
  // the clamped values, and differences must be taken there).
  Eigen::VectorXd clamped(const Eigen::VectorXd& z) const;
  // The scale of parameter i: value = scale * z.
  double scale(int i) const { return scales_[i]; }

  void residuals(const Eigen::VectorXd& z, Eigen::VectorXd& r) const;
  // Central differences; a segment's state moves only that segment's residuals.
  void jacobian(const Eigen::VectorXd& z, Eigen::MatrixXd& J) const;

  // Per experiment and output: the unweighted RMS of the residuals at z.
  std::vector<std::vector<double>> rms(const Eigen::VectorXd& z) const;
  // The model's values of each compared output at each row, per experiment (rows x outputs), at
  // z; NaN where a row is not compared or lies in no segment.
  std::vector<Eigen::MatrixXd> modelled(const Eigen::VectorXd& z) const;
  // Weights each output by 1 / its RMS (per experiment), so each signal counts by its noise.
  void set_weights(const std::vector<std::vector<double>>& rms);

 private:
  // Segments of at most per_segment rows over rows [first_row, end_row) of experiment e.
  void add_segments(int e, int first_row, int end_row, int per_segment, bool states_estimated);
  struct Segment {
    int experiment, first, last;  // rows, inclusive
    int residual_offset;          // first residual
    int state_offset;             // first unknown of its state, -1: the diagram's initial state
  };
  void simulate(const Block& block, const Segment& s, const Eigen::VectorXd& z, double* r) const;
  bool valid(const Eigen::VectorXd& z) const;  // within the bounds, and the block accepts the values

  const ModelBlock& model_;
  std::vector<FitParameter> parameters_;
  std::vector<Experiment> experiments_;
  FitSettings settings_;
  std::vector<Segment> segments_;
  std::vector<int> delay_rows_;  // per experiment: --delay in rows
  std::vector<double> scales_;
  std::vector<std::vector<double>> weights_;
  int num_unknowns_ = 0, num_residuals_ = 0, num_ignored_ = 0;
};

}  // namespace rigflow::fit
