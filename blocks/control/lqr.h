// lqr: linear-quadratic regulator u = u0 - K (x - x0), with K designed from Q and R.
//   inputs:  x (n) the state measurement
//   outputs: u (m) the command
//   parameters:
//     Q (n x n, or a row of n values meaning diag), R (m x m) — the cost of equation
//        J = integral of (x - x0)^T Q (x - x0) + (u - u0)^T R (u - u0) dt
//     either A (n x n) and B (n x m): the linear model, operating point x0 (default 0), u0 (0)
//     or plant: NAME of a block in the diagram, and an operating point: `fix:` {state or input
//        name: value} for a trim (control::trim_block, starting from x0/u0 or zeros), or
//        explicit x0 and u0. The plant is trimmed and linearised in prepare(), before the
//        diagram is compiled (control::linearize_block), and A, B are its Jacobians there.
//     K (m x n, optional): a given gain; then Q and R are not used. K alone (no A, B, plant) is a
//        plain state feedback about x0, u0, e.g. a servo holding one joint.
//   equations: K = R^-1 B^T P with A^T P + P A - P B R^-1 B^T P + Q = 0 (control::lqr_gain);
//              u = u0 - K (x - x0).
#pragma once

#include <string>
#include <utility>
#include <vector>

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
  void prepare(const Diagram& diagram) override;
  // K (row-major) and the operating point x0, u0 (set-points) can change while running.
  std::vector<Tunable> tunable_parameters() const override;
  double tunable_value(int parameter, int element) const override;
  void set_tunable(int parameter, int element, double value) override;

  // The design, for `rigflow analyze` and tests (complete after prepare()).
  const Eigen::MatrixXd& K() const { return K_; }
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::VectorXd& x0() const { return x0_; }
  const Eigen::VectorXd& u0() const { return u0_; }
  const std::string& plant() const { return settings_.plant; }
  // True when the block carries a linear model (A, B), i.e. it can be analysed.
  bool has_model() const { return A_.size() > 0; }
  // True when K was designed here (false when it was given).
  bool designed() const { return settings_.K.size() == 0; }

 private:
  void design();  // K from A, B, Q, R (or the given K), with size checks

  LqrSettings settings_;
  Eigen::MatrixXd A_, B_, K_;
  Eigen::VectorXd x0_, u0_;
  bool prepared_ = false;  // prepare() may be called early by a block that needs K
};

void register_lqr(BlockRegistry& registry);

}  // namespace rigflow
