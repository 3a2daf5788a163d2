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
// The discrete counterpart is dlqr (dlqr.h); both are a StateFeedbackBlock (state_feedback.h).
#pragma once

#include "blocks/control/state_feedback.h"

namespace rigflow {

using LqrSettings = StateFeedbackSettings;  // without N, Ad, Bd and sample_period

class Lqr : public StateFeedbackBlock {
 public:
  explicit Lqr(LqrSettings settings);
  std::string type_name() const override { return "lqr"; }
};

void register_lqr(BlockRegistry& registry);

}  // namespace rigflow
