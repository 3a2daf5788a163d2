// Fixed-step integration (classic RK4 or forward Euler) of a compiled diagram's continuous state.
// Used offline (--solver rk4|euler) and by the real-time executor; steps allocate nothing.
#pragma once

#include <Eigen/Core>

#include "framework/compiled_diagram.h"

namespace rigflow {

enum class FixedStepMethod { kEuler, kRk4 };

class FixedStepIntegrator {
 public:
  FixedStepIntegrator(const CompiledDiagram& compiled, FixedStepMethod method);

  // Advances ws.states from t to t + h. Leaves outputs computed at the stage points; call
  // compiled.calc_outputs(ws, t + h) for outputs consistent with the new state.
  void step(Workspace& ws, double t, double h);

 private:
  void derivative_at(Workspace& ws, double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx);

  const CompiledDiagram& compiled_;
  FixedStepMethod method_;
  Eigen::VectorXd x0_, stage_, k1_, k2_, k3_, k4_;
};

}  // namespace rigflow
