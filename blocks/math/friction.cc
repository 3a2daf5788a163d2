#include "blocks/math/friction.h"

#include <cmath>
#include <stdexcept>

namespace rigflow {

Friction::Friction(double coulomb, double static_force, double viscous)
    : coulomb_(coulomb), static_(static_force), viscous_(viscous) {
  if (!(std::isfinite(coulomb) && coulomb >= 0.0)) throw std::invalid_argument("'coulomb' must not be negative");
  if (!(std::isfinite(static_force) && static_force >= coulomb))
    throw std::invalid_argument("'static' must be at least 'coulomb' (breaking away takes at least the sliding force)");
  if (!(std::isfinite(viscous) && viscous >= 0.0)) throw std::invalid_argument("'viscous' must not be negative");
  declare_input("v", 1);
  declare_input("f", 1);
  declare_output("force", 1, Feedthrough::kAll);
  declare_zero_crossings(3);
  declare_modes(1);
}

Friction::Mode Friction::at_rest(double f) const {
  if (f > static_) return kForwards;
  if (f < -static_) return kBackwards;
  return kStuck;
}

void Friction::calc_outputs(const Context& context) const {
  const double v = context.input(0)[0], f = context.input(1)[0];
  double& force = context.output(0)[0];
  switch (context.modes()[0]) {
    case kStuck: force = -f; break;
    case kForwards: force = -(coulomb_ + viscous_ * v); break;
    case kBackwards: force = coulomb_ - viscous_ * v; break;
    default: force = 0.0; break;  // undecided: only before the first settling
  }
}

void Friction::calc_zero_crossings(const Context& context) const {
  const double v = context.input(0)[0], f = context.input(1)[0];
  double* z = context.zero_crossings();
  const bool stuck = context.modes()[0] == kStuck;
  // The crossings of the other modes hold constants of their live side's sign, so that a mode
  // change cannot be mistaken for a crossing.
  z[0] = stuck ? 1.0 : v;
  z[1] = stuck ? f - static_ : -1.0;
  z[2] = stuck ? f + static_ : 1.0;
}

void Friction::update_modes(const Context& context) const {
  const double v = context.input(0)[0], f = context.input(1)[0];
  int& mode = context.modes()[0];
  if (mode == kStuck) {
    // Only the force breaks a stuck body away; v is near 0 but not exactly.
    if (at_rest(f) != kStuck) mode = at_rest(f);
    return;
  }
  // Undecided, or sliding with a velocity that jumped (a reset) to the other side.
  if (mode == kUndecided || (mode == kForwards && v < 0.0) || (mode == kBackwards && v > 0.0))
    mode = v > 0.0 ? kForwards : v < 0.0 ? kBackwards : at_rest(f);
}

void Friction::on_zero_crossing(const Context& context, int index, int direction) const {
  int& mode = context.modes()[0];
  const double f = context.input(1)[0];
  if (index == 0) {
    // Sliding, v reached 0: it sticks, or slides on the other way if the force is too large.
    const bool stops = (mode == kForwards && direction < 0) || (mode == kBackwards && direction > 0);
    if (stops) mode = at_rest(f) == kStuck ? kStuck : (direction < 0 ? kBackwards : kForwards);
    return;
  }
  if (mode != kStuck) return;
  if (index == 1 && direction > 0) mode = kForwards;
  if (index == 2 && direction < 0) mode = kBackwards;
}

void register_friction(BlockRegistry& registry) {
  registry.add({"friction", "math",
                "Coulomb and viscous friction with stiction: stuck and sliding modes, changes located exactly.",
                {{"v", "1", "the body's velocity relative to the surface"},
                 {"f", "1", "the other forces on the body, which friction balances while it is stuck"}},
                {{"force", "1", "the friction force on the body"}},
                {{"coulomb", "number", "", "the sliding (Coulomb) friction force (required, >= 0)", "any"},
                 {"static", "number", "coulomb", "the largest force stiction holds (>= coulomb)", "any"},
                 {"viscous", "number", "0", "the viscous coefficient: force per unit of velocity", "any"}},
                "sliding: force = -(coulomb sign(v) + viscous v); stuck while |f| <= static: force = -f",
                UnitFlow::kFromParameter, "coulomb, static"},
               [](const BlockParameters& p) {
                 if (!p.has("coulomb")) p.fail("coulomb", "'coulomb' is required: the sliding friction force");
                 p.require_alike({"coulomb", "static"});
                 const double coulomb = p.number("coulomb", 0.0);
                 if (!(coulomb >= 0.0)) p.fail("coulomb", "'coulomb' must not be negative");
                 const double static_force = p.number("static", coulomb);
                 if (!(static_force >= coulomb)) p.fail("static", "'static' must be at least 'coulomb'");
                 const double viscous = p.number("viscous", 0.0);
                 if (!(viscous >= 0.0)) p.fail("viscous", "'viscous' must not be negative");
                 return std::make_unique<Friction>(coulomb, static_force, viscous);
               });
}

}  // namespace rigflow
