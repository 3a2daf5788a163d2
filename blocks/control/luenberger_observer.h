// luenberger_observer: a state observer for the linear model of estimator_model.h,
//   continuous:  x_hat' = A x_hat + B u + L (y - C x_hat - D u)
//   discrete (with 'period' h, evaluated at t_k = k h, outputs held in between):
//                x_hat[k+1] = Ad x_hat[k] + Bd u[k] + L (y[k] - C x_hat[k] - D u[k])
// (the prediction form: x_hat[k] uses the measurements up to k - 1). The estimation error
// e = x - x_hat obeys e' = (A - L C) e (or e[k+1] = (Ad - L C) e[k]).
//   inputs:  u (m) the known input, y (p) the measurement
//   outputs: x_hat (n) the estimate; y_hat (p) = C x_hat + D u (direct in u only if D != 0)
//   parameters:
//     the model: A, B (continuous; discretised by zero-order hold at h if 'period' is given) or
//        Ad, Bd (needs 'period'); C; D (default zeros); or plant (with C, and fix, x_op, u_op):
//        the plant linearised at its operating point in the design stage (estimator_plant.h)
//     L (n x p): a given gain, or
//     poles: the n eigenvalues of A - L C (s-plane, or z-plane when discrete): numbers, or
//        [re, im] for the pair re +- im i; method: robust (default: Kautsky-Nichols-Van Dooren,
//        any number of outputs, each pole at most rank(C) times) or ackermann (one output only,
//        repeated poles allowed); control::place_observer_poles.
//     x0 (n, default zeros): the initial estimate (with a plant: the operating point, not x0).
#pragma once

#include <array>
#include <memory>

#include "blocks/control/estimator_model.h"
#include "framework/control/place.h"
#include "framework/design.h"

namespace rigflow {

struct LuenbergerSettings {
  EstimatorModelSettings model;
  Eigen::MatrixXd L;       // empty: placed from `poles`
  Eigen::VectorXcd poles;  // empty: L given
  control::PlacementMethod method = control::PlacementMethod::kRobust;
  Eigen::VectorXd x0;      // empty: zeros
};

class LuenbergerObserver : public Block {
 public:
  explicit LuenbergerObserver(LuenbergerSettings settings);
  std::string type_name() const override { return "luenberger_observer"; }
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  void update_discrete_state(const Context& context) const override;
  std::vector<DesignDependency> design_dependencies() const override;
  bool has_design() const override { return true; }
  std::shared_ptr<const DesignResult> design(DesignContext& context) const override;

 private:
  bool discrete() const { return settings_.model.sample_period > 0; }
  // L for the model, and the workspace values of the matrices below (in Slot order).
  std::shared_ptr<EstimatorDesign> design_on(const EstimatorModel& model, const Eigen::VectorXd& x_op,
                                             const Eigen::VectorXd& u_op, std::vector<Eigen::VectorXd>& values) const;
  // The right-hand side in deviations, A dx + B du + L (dy - C dx - D du) = F dx + G u + L y + c,
  // with F = A - L C, G = B - L D and c = -(B u_op + L C x_op) formed once, so evaluation needs
  // no temporary.
  template <class Out>
  void step(const Context& context, const double* deviation, Out&& out) const;

  enum Slot { kF, kG, kL, kC, kD, kOffset, kXop, kYop, kSlots };  // kYop: C x_op
  LuenbergerSettings settings_;
  std::array<int, kSlots> slot_{};  // parameter indices (row-major matrices)
  std::shared_ptr<const EstimatorDesign> given_;  // designed when built (no plant)
  bool has_feedthrough_ = false;
};

void register_luenberger_observer(BlockRegistry& registry);

}  // namespace rigflow
