// bicycle_turn_lqr: LQ regulator for a bicycle block's lean and steer, designed in the design
// stage (framework/design.h), either at the optimal-posture steady turn (paper 002) or at upright straight running.
//   inputs: x (4) = [lean, steer, lean rate, steer rate] (a bicycle_whipple's `state` output)
//   outputs: u (2) = [lean torque, steer torque]; lean_torque (1), steer_torque (1)
//   parameters: plant (name of a bicycle_whipple block), speed (m/s), radius (m, positive turns
//     right), design ("turn" or "straight"), Q (4 values for a diagonal, or 4x4),
//     R (2 values or 2x2)
//   equations: design "turn": (x0, u0, A, B) = control::optimal_posture_turn(plant, radius,
//     speed): the posture where the lean torque is zero, the torques holding it (feed-forward)
//     and the linearisation there; design "straight": x0 = 0, u0 = 0 and the linearisation at
//     upright straight running at `speed` (the earlier approach, which ignores the turn).
//     K = R^-1 B^T P (control::lqr_gain);  u = u0 - K (x - x0).
#pragma once

#include <Eigen/Core>
#include <string>

#include "framework/design.h"
#include "framework/registry.h"

namespace rigflow {

class BicycleTurnLqr : public Block {
 public:
  BicycleTurnLqr(std::string plant, double speed, double radius, bool at_turn, const Eigen::Matrix4d& q,
                 const Eigen::Matrix2d& r);
  std::string type_name() const override { return "bicycle_turn_lqr"; }
  void calc_outputs(const Context& context) const override;
  std::vector<DesignDependency> design_dependencies() const override { return {{"plant", plant_}}; }
  // A StateFeedbackDesign: the linearisation (A, B), gain K and operating point (x0, u0).
  std::shared_ptr<const DesignResult> design(DesignContext& context) const override;

 private:
  std::string plant_;
  double speed_, radius_;
  bool at_turn_;
  Eigen::Matrix4d q_;
  Eigen::Matrix2d r_;
  int gain_, x0_, u0_;  // parameter indices (K row-major 2x4), set by the design
};

void register_bicycle_turn_lqr(BlockRegistry& registry);

}  // namespace rigflow
