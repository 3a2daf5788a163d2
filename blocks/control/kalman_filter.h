// kalman_filter: a discrete Kalman filter sampled every `period` h (evaluated at t_k = k h,
// outputs held in between), on the model of estimator_model.h
//   x[k+1] = Ad x[k] + Bd u[k] + w[k],   y[k] = C x[k] + D u[k] + v[k],
//   E[w w^T] = Qn, E[v v^T] = Rn, E[w v^T] = N (default 0),
// where Ad, Bd are given or are A, B discretised by zero-order hold at h. Qn is the covariance
// of the noise added to the discrete state at each step (not a continuous spectral density).
//
// Form: the current estimator. The state is the prediction x_hat[k|k-1]; at a hit k, with the
// innovation e[k] = y[k] - C x_hat[k|k-1] - D u[k] and S = C P C^T + Rn (P = P[k|k-1]),
//   x_hat[k|k]   = x_hat[k|k-1] + M e[k],                 M = P C^T S^-1        (output x_hat)
//   x_hat[k+1|k] = Ad x_hat[k|k-1] + Bd u[k] + L e[k],    L = (Ad P C^T + N) S^-1
// so x_hat is the filtered estimate using y[k] (direct feedthrough from u and y), and the error
// of the prediction obeys e[k+1|k] = (Ad - L C) e[k|k-1] plus noise: the estimator poles are the
// eigenvalues of Ad - L C.
//   gain: steady_state (default): P the stabilising solution of the filter DARE
//           P = Ad P Ad^T - (Ad P C^T + N) S^-1 (Ad P C^T + N)^T + Qn  (control::solve_dare on the
//           dual pair (Ad^T, C^T)), and M, L fixed;
//         time_varying: P[0|-1] = P0 and P[k+1|k] = Ad P Ad^T + Qn - L S L^T at every hit.
//   inputs:  u (m) the known input, y (p) the measurement
//   outputs: x_hat (n) = x_hat[k|k]; innovation (p) = e[k]
//   parameters: period (required); A, B or Ad, Bd; C; D; Qn (n x n, or a row meaning diag);
//     Rn (p x p, or a row); N (n x p); gain; P0 (n x n or a row; time_varying only, required
//     there); x0 (n, default zeros): x_hat[0|-1]; or, instead of the model matrices, plant (with
//     C, and fix, x_op, u_op): the plant linearised at its operating point in the design stage
//     and discretised at the period (estimator_plant.h); the first prediction is then x_op.
//   measurement_delay d (samples, default 0): y[k] = C x[k-d] + D u[k-d], a sensor's sample-and-hold
//     and a link's latency; the filter runs on the model with the d pending measurements as states
//     (delay_measurement in estimator_model.h; Qn stays n x n, the pending measurements get no process
//     noise) and x_hat is still the estimate of the plant's x[k]. Steady-state gain, no N, with it.
// (A, C) must be detectable (every mode |lambda| >= 1 seen by C): otherwise a placed error says
// which mode is not.
#pragma once

#include <array>
#include <memory>

#include "blocks/control/estimator_model.h"
#include "framework/design.h"

namespace rigflow {

struct KalmanSettings {
  EstimatorModelSettings model;  // sample_period required
  Eigen::MatrixXd Qn, Rn, N;     // N may be empty
  bool time_varying = false;
  Eigen::MatrixXd P0;            // time_varying only
  Eigen::VectorXd x0;            // empty: zeros
  int measurement_delay = 0;     // samples
};

class KalmanFilter : public Block {
 public:
  explicit KalmanFilter(KalmanSettings settings);
  std::string type_name() const override { return "kalman_filter"; }
  void calc_outputs(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;
  std::vector<DesignDependency> design_dependencies() const override;
  bool has_design() const override { return true; }
  std::shared_ptr<const DesignResult> design(DesignContext& context) const override;
  // The time-varying filter's per-run matrices, sized once.
  std::unique_ptr<BlockScratch> make_scratch(const std::vector<Eigen::VectorXd>& parameters) const override;

 private:
  // The gains for the model (checks detectability; solves the DARE), and the workspace values of
  // the matrices below in Slot order.
  std::shared_ptr<EstimatorDesign> design_on(const EstimatorModel& model, const Eigen::VectorXd& x_op,
                                             const Eigen::VectorXd& u_op, std::vector<Eigen::VectorXd>& values) const;
  // Row-major matrices in the workspace. The state is the deviation dx = x_pred - x_op; the
  // innovation e = y - C dx - D u - C x_op. Steady state: the prediction F dx + G u + L y + offset,
  // F = Ad - L C, G = Bd - L D, offset = -(Bd u_op + L C x_op). Time-varying: Ad dx + Bd u + L e +
  // offset, offset = -Bd u_op.
  enum Slot { kA, kB, kC, kD, kL, kM, kF, kG, kOffset, kXop, kCXop, kSlots };
  KalmanSettings settings_;
  std::array<int, kSlots> slot_{};
  std::shared_ptr<const EstimatorDesign> given_;  // designed when built (no plant)
  Eigen::MatrixXd Qn_, Rn_, N_;  // on the filter's state: the model's n plus p per pending measurement
  bool time_varying_ = false;
  int states_ = 0;               // the filter's state; x_hat is its first outputs()[0].width
};

void register_kalman_filter(BlockRegistry& registry);

}  // namespace rigflow
