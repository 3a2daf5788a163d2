// second_order_integrator: a point mass driven by an acceleration, optionally stopped by a floor
// that it bounces on (a bouncing ball, a hard end stop).
//   inputs: a (1) = the acceleration
//   outputs: x (1) = the position, v (1) = the velocity; neither depends directly on a
//   states: [x, v]
//   parameters: x0, v0 (initial position and velocity), lower (optional lower limit on x),
//     restitution e in [0, 1] (default 1: an elastic floor), rest_speed (default 1e-3: a rebound
//     slower than this ends the bouncing)
//   equations: dx/dt = v, dv/dt = a while flying.
//     Impact: when x reaches `lower` moving down (a zero crossing, located by CVODE), x is put
//     exactly on `lower` and v <- -e v.
//     Rest: a rebound slower than rest_speed would be followed by infinitely many ever shorter
//     bounces in a finite time (Zeno behaviour), so instead the mass rests on the floor:
//     x = lower, v = 0, dx/dt = dv/dt = 0, until a turns positive (a second zero crossing
//     function, the same index, switched by the mode), when it takes off again.
#pragma once

#include <limits>

#include "framework/registry.h"

namespace rigflow {

class SecondOrderIntegrator : public Block {
 public:
  SecondOrderIntegrator(double x0, double v0, double lower = -std::numeric_limits<double>::infinity(),
                        double restitution = 1.0, double rest_speed = 1e-3);
  std::string type_name() const override { return "second_order_integrator"; }
  void calc_outputs(const Context& context) const override;
  void calc_derivatives(const Context& context) const override;
  void calc_zero_crossings(const Context& context) const override;
  void update_modes(const Context& context) const override;
  void on_zero_crossing(const Context& context, int index, int direction) const override;

 private:
  enum Mode { kFlying = 0, kResting = 1 };
  // The collision law: x onto the floor, the velocity reversed and scaled by e.
  void impact(double* state) const;
  bool on_floor(double x) const;

  double lower_, restitution_, rest_speed_;
  bool limited_;
};

void register_second_order_integrator(BlockRegistry& registry);

}  // namespace rigflow
