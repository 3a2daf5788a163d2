// lqr: linear-quadratic regulator u = u0 - K (x - x0), with K designed from Q and R.
//   inputs:  x (n) the state measurement
//   outputs: u (m) the command
//   parameters:
//     Q (n x n, or a row of n values meaning diag), R (m x m) — the cost of equation
//        J = integral of (x - x0)^T Q (x - x0) + (u - u0)^T R (u - u0) dt
//     either A (n x n) and B (n x m): the linear model, operating point x0 (default 0), u0 (0)
//     or plant: NAME of a block in the diagram, and an operating point: `fix:` {state or input
//        name: value} for a trim (control::trim_block, starting from x0/u0 or zeros), or
//        explicit x0 and u0. The plant is trimmed and linearised in the design stage, before the
//        diagram is compiled (control::linearize_block), and A, B are its Jacobians there.
//     K (m x n, optional): a given gain; then Q and R are not used. K alone (no A, B, plant) is a
//        plain state feedback about x0, u0, e.g. a servo holding one joint.
//   equations: K = R^-1 B^T P with A^T P + P A - P B R^-1 B^T P + Q = 0 (control::lqr_gain);
//              u = u0 - K (x - x0).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "framework/design.h"
#include "framework/registry.h"

namespace rigflow {

struct LqrSettings {
  Eigen::MatrixXd Q, R;
  Eigen::MatrixXd A, B;  // empty when a plant is named
  Eigen::MatrixXd K;     // empty unless given
  std::string plant;     // empty when A and B are given
  std::vector<std::pair<std::string, double>> fix;  // trim conditions (plant only)
  Eigen::VectorXd x0, u0;  // operating point, or the trim's starting guess; may be empty
};

class Lqr : public Block {
 public:
  explicit Lqr(LqrSettings settings);
  std::string type_name() const override { return "lqr"; }
  void calc_outputs(const Context& context) const override;
  // With a named plant: the trim and linearisation of that block (read as built).
  std::vector<DesignDependency> design_dependencies() const override;
  // Every lqr has a design: its StateFeedbackDesign is what `rigflow analyze` and a supervisor's
  // coefficients_from read.
  bool has_design() const override { return true; }
  std::shared_ptr<const DesignResult> design(DesignContext& context) const override;

 private:
  // K from A, B, Q, R (or the given K), with size checks; x0, u0 as given (or zeros).
  std::shared_ptr<StateFeedbackDesign> design_on(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::VectorXd x0,
                                                 Eigen::VectorXd u0) const;

  LqrSettings settings_;
  // Parameter indices; K (row-major), x0 and u0 are tunable set-points while running.
  int K_ = -1, x0_ = -1, u0_ = -1;
  std::shared_ptr<const StateFeedbackDesign> given_;  // designed when the block was built (no plant)
};

void register_lqr(BlockRegistry& registry);

}  // namespace rigflow
