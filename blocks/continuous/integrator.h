// integrator: continuous integration, optionally held between limits.
//   inputs: in (width n)
//   outputs: out (n) = the state
//   parameters: x0 (initial value, its length sets n), lower, upper (optional limits)
//   equation: dx/dt = in, except that x stops at a limit while `in` pushes it outward;
//   reaching and leaving a limit are zero crossings, so both are located exactly.
#pragma once

#include <limits>

#include "framework/registry.h"

namespace rigflow {

class Integrator : public Block {
 public:
  Integrator(const Eigen::VectorXd& x0, double lower = -std::numeric_limits<double>::infinity(),
             double upper = std::numeric_limits<double>::infinity());
  std::string type_name() const override { return "integrator"; }
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  // out[i] is x[i]; dx[i]/dt is in[i] (or 0 at a limit).
  std::optional<BlockJacobianPattern> jacobian_pattern() const override;
  bool has_analytic_jacobian() const override { return true; }
  void calc_jacobian(const Context& context, BlockJacobianValues& values) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;

 private:
  enum Mode { kFree = 0, kAtUpper = 1, kAtLower = 2 };
  int width_;
  double lower_, upper_;
  bool limited_;
};

void register_integrator(BlockRegistry& registry);

}  // namespace rigflow
