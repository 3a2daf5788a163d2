#include "framework/fixed_step.h"

namespace rigflow {

FixedStepIntegrator::FixedStepIntegrator(const CompiledDiagram& compiled, FixedStepMethod method)
    : compiled_(compiled), method_(method) {
  const int n = compiled.num_states();
  x0_.resize(n);
  stage_.resize(n);
  k1_.resize(n);
  k2_.resize(n);
  k3_.resize(n);
  k4_.resize(n);
}

void FixedStepIntegrator::derivative_at(Workspace& ws, double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
  ws.states = x;  // same size: a copy, no allocation
  compiled_.calc_derivatives(ws, t);
  dx = ws.derivatives;
}

void FixedStepIntegrator::step(Workspace& ws, double t, double h) {
  if (compiled_.num_states() == 0) return;
  x0_ = ws.states;
  if (method_ == FixedStepMethod::kEuler) {
    derivative_at(ws, t, x0_, k1_);
    ws.states = x0_ + h * k1_;
    return;
  }
  derivative_at(ws, t, x0_, k1_);
  stage_ = x0_ + (0.5 * h) * k1_;
  derivative_at(ws, t + 0.5 * h, stage_, k2_);
  stage_ = x0_ + (0.5 * h) * k2_;
  derivative_at(ws, t + 0.5 * h, stage_, k3_);
  stage_ = x0_ + h * k3_;
  derivative_at(ws, t + h, stage_, k4_);
  ws.states = x0_ + (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
}

StepEndCrossings::StepEndCrossings(const CompiledDiagram& compiled) : compiled_(compiled) {
  previous_.setZero(compiled.num_zero_crossings());
  directions_.setZero(compiled.num_zero_crossings());
}

void StepEndCrossings::remember(Workspace& ws, double t) {
  if (compiled_.num_zero_crossings() == 0) return;
  compiled_.calc_zero_crossings(ws, t);
  previous_ = ws.zero_crossings;  // same size: a copy, no allocation
}

int StepEndCrossings::fire(Workspace& ws, double t) {
  const int count = compiled_.num_zero_crossings();
  if (count == 0) return 0;
  compiled_.calc_zero_crossings(ws, t);
  int fired = 0;
  for (int i = 0; i < count; ++i) {
    const double before = previous_[i], now = ws.zero_crossings[i];
    directions_[i] = (before < 0 && now >= 0) ? 1 : (before > 0 && now <= 0) ? -1 : 0;
    if (directions_[i] == 0) continue;
    compiled_.on_zero_crossing(ws, i, directions_[i]);
    ++fired;
  }
  if (fired > 0) compiled_.settle_modes(ws, t);
  return fired;
}

}  // namespace rigflow
