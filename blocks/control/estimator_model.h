// What luenberger_observer and kalman_filter share: the linear model they estimate on,
//   x' = A x + B u  (continuous)  or  x[k+1] = Ad x[k] + Bd u[k]  (discrete, at the period h),
//   y = C x + D u,
// given as A, B (discretised by zero-order hold at h when the estimator is discrete) or as Ad,
// Bd (discrete only), with C and D (default zeros), or as a named `plant` linearised in the
// design stage (estimator_plant.h); and the reading of a list of poles.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "framework/registry.h"

namespace rigflow {

struct EstimatorModelSettings {
  Eigen::MatrixXd A, B;    // continuous model
  Eigen::MatrixXd Ad, Bd;  // discrete model at the period
  Eigen::MatrixXd C, D;    // D may be empty (zeros)
  double sample_period = 0.0;  // 0: a continuous estimator
  // The plant route, instead of A, B (Ad, Bd): the block trimmed (with `fix`) and linearised at
  // the operating point x_op, u_op (the trim's starting guess; zeros if empty).
  std::string plant;
  std::vector<std::pair<std::string, double>> fix;
  Eigen::VectorXd x_op, u_op;
  // Plant only: one constant (random-walk) bias state per listed row of C, appended after the
  // plant's states; row i then reads C x + b. The augmented model is [[A, 0], [0, 0]], [B; 0],
  // [C, E] with E(i, j) = 1 for the j-th listed row i.
  std::vector<int> bias_on;
  bool from_plant() const { return !plant.empty(); }
};

// The model the estimator runs on: continuous, or discrete at sample_period (A, B then hold Ad, Bd).
struct EstimatorModel {
  Eigen::MatrixXd A, B, C, D;
  double sample_period = 0.0;
  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
};

// Checks the choice of model and the sizes, and discretises. Throws std::invalid_argument.
EstimatorModel estimator_model(const EstimatorModelSettings& settings);

// The port widths of an estimator on a named plant, known before the design stage: n and p from
// C (p x n) plus one state per 'bias_on' row, m from D or u_op, else inherited from the signal wired to `u` (kInheritedWidth).
// Checks that no matrix model is given with the plant. Throws std::invalid_argument.
struct EstimatorWidths {
  int states = 0, inputs = 0, outputs = 0;
};
EstimatorWidths plant_route_widths(const EstimatorModelSettings& settings);

// Reads A, B, Ad, Bd, C, D, plant, fix, x_op, u_op (whichever are given) and 'period': required and positive when
// `discrete_only`, else optional with 0 (the default) meaning continuous.
EstimatorModelSettings read_estimator_model(const BlockParameters& p, bool discrete_only);
// Their documentation; `discrete_only` for the Kalman filter, whose period is required.
std::vector<ParameterDoc> estimator_model_docs(bool discrete_only);

// A discrete model whose measurement arrives `samples` periods late, y[k] = C x[k-d] + D u[k-d]
// (a sensor's sample-and-hold and a link's latency): the state gains the d measurements on their
// way, z = [x; w_1; ...; w_d] with w_1[k+1] = C x[k] + D u[k], w_j[k+1] = w_{j-1}[k] and
// y[k] = w_d[k]. The operating point's pending measurements are y_op = C x_op + D u_op.
void delay_measurement(int samples, EstimatorModel& model, Eigen::VectorXd& x_op, const Eigen::VectorXd& u_op);

// A list of poles: each entry a number (a real pole) or [re, im] (the pair re +- im i).
Eigen::VectorXcd read_poles(const BlockParameters& p, const std::string& key);

// A row of n > 1 values written for a covariance means diag(values).
Eigen::MatrixXd diagonal_if_row(const Eigen::MatrixXd& m);

}  // namespace rigflow
