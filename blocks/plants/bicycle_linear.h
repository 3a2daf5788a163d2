// bicycle_linear: the linearised benchmark bicycle (Meijaard et al. 2007) at a fixed forward speed.
//   inputs: lean_torque (1), steer_torque (1)
//   outputs: state (4) = [lean, steer, lean rate, steer rate]; lean, steer, lean_rate, steer_rate (1 each)
//   parameters: speed v (m/s), initial lean, steer, lean_rate, steer_rate, and every parameter of
//     the Whipple bicycle (blocks/plants/bicycle_parameters.h; defaults: the benchmark, Table 1)
//   equations: M q'' + v C1 q' + (g K0 + v^2 K2) q = [lean torque, steer torque], q = [lean, steer],
//     with M, C1, K0, K2 computed from the parameters by the closed forms of the paper's Appendix A.
//   Signs as in the benchmark: lean positive to the right, steer positive to the right.
#pragma once

#include <Eigen/Core>

#include "blocks/plants/bicycle_parameters.h"
#include "framework/registry.h"

namespace rigflow {

class BicycleLinear : public Block {
 public:
  BicycleLinear(const BicycleParameters& parameters, double speed, const Eigen::Vector4d& initial_state);
  std::string type_name() const override { return "bicycle_linear"; }
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  // Its own Jacobian: each output on its state element, the derivatives on A's and B's nonzeros.
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;

  const Eigen::Matrix4d& a() const { return a_; }
  const Eigen::Matrix<double, 4, 2>& b() const { return b_; }

 private:
  Eigen::Matrix4d a_;
  Eigen::Matrix<double, 4, 2> b_;
};

void register_bicycle_linear(BlockRegistry& registry);

}  // namespace rigflow
