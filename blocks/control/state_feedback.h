// What the lqr and dlqr blocks share: a state feedback u = u0 - K (x - x0) whose K is designed
// from Q and R on a linear model given as matrices or obtained in the design stage by trimming
// and linearising a named plant. A positive sample_period makes it the discrete design (dlqr):
// the model is then discrete (given as Ad, Bd, or A, B discretised by zero-order hold), K solves
// the DARE, and the block samples x and holds u at the period.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "framework/design.h"
#include "framework/registry.h"

namespace rigflow {

struct StateFeedbackSettings {
  Eigen::MatrixXd Q, R;
  Eigen::MatrixXd N;       // cross cost (dlqr only); may be empty
  Eigen::MatrixXd A, B;    // continuous model; empty when a plant is named
  Eigen::MatrixXd Ad, Bd;  // discrete model (dlqr only)
  Eigen::MatrixXd K;       // empty unless given
  std::string plant;       // empty when a model is given
  std::vector<std::pair<std::string, double>> fix;  // trim conditions (plant only)
  Eigen::VectorXd x0, u0;  // operating point, or the trim's starting guess; may be empty
  double sample_period = 0.0;  // 0: continuous (lqr)
};

class StateFeedbackBlock : public Block {
 public:
  void calc_outputs(const Context& context) const override;
  // u on every element of x, with value -K (tunable, so every entry).
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;
  // With a named plant: the trim and linearisation of that block (read as built).
  std::vector<DesignDependency> design_dependencies() const override;
  // Every one has a design: its StateFeedbackDesign is what `rigflow analyze` and a supervisor's
  // coefficients_from read.
  bool has_design() const override { return true; }
  std::shared_ptr<const DesignResult> design(DesignContext& context) const override;

 protected:
  explicit StateFeedbackBlock(StateFeedbackSettings settings);

 private:
  bool discrete() const { return settings_.sample_period > 0.0; }
  // K from the model (or the given K), with size checks; `continuous` says whether A, B are a
  // continuous model (a dlqr then discretises it first).
  std::shared_ptr<StateFeedbackDesign> design_on(Eigen::MatrixXd A, Eigen::MatrixXd B, bool continuous,
                                                 Eigen::VectorXd x0, Eigen::VectorXd u0) const;

  StateFeedbackSettings settings_;
  // Parameter indices; K (row-major), x0 and u0 are tunable set-points while running.
  int K_ = -1, x0_ = -1, u0_ = -1;
  std::shared_ptr<const StateFeedbackDesign> given_;  // designed when the block was built (no plant)
};

// `fix`: trim conditions, a mapping of plant state names or inputs 'port[i]' to values (also read
// by the estimators' plant route).
std::vector<std::pair<std::string, double>> read_trim_conditions(const BlockParameters& p);

// The parameters both blocks document and read: Q, R, A, B, K, plant, fix, x0, u0.
std::vector<ParameterDoc> state_feedback_parameter_docs();
StateFeedbackSettings read_state_feedback_settings(const BlockParameters& p);

}  // namespace rigflow
