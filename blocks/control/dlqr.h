// dlqr: discrete linear-quadratic regulator u[k] = u0 - K (x[k] - x0), sampled every
// period: x is read at the sample hits t_k = k h and u held until the next one.
//   inputs:  x (n) the state measurement
//   outputs: u (m) the command (piecewise constant)
//   parameters:
//     period h (s, > 0, required)
//     Q (n x n, or a row meaning diag), R (m x m), N (n x m, optional): the cost
//        J = sum over k of dx^T Q dx + 2 dx^T N du + du^T R du,  dx = x[k] - x0, du = u[k] - u0
//     the model, one of:
//        Ad, Bd: a discrete model x[k+1] = Ad x[k] + Bd u[k] at the period h;
//        A, B: a continuous model, discretised by zero-order hold at h (control::c2d);
//        plant: NAME with `fix:` or x0/u0, trimmed and linearised in the design stage as for lqr,
//           then discretised by zero-order hold at h.
//     K (m x n, optional): a given gain; then Q, R and N are not used.
//   equations: K = (R + Bd^T P Bd)^-1 (Bd^T P Ad + N^T), P the stabilising solution of the DARE
//              (control::dlqr_gain); u = u0 - K (x - x0).
#pragma once

#include "blocks/control/state_feedback.h"

namespace rigflow {

class Dlqr : public StateFeedbackBlock {
 public:
  explicit Dlqr(StateFeedbackSettings settings);
  std::string type_name() const override { return "dlqr"; }
};

void register_dlqr(BlockRegistry& registry);

}  // namespace rigflow
