// Fixed-step integration (classic RK4 or forward Euler) of a compiled diagram's continuous state,
// and the detection of zero crossings at step ends. The one fixed-step core: the offline run
// (--solver rk4|euler, framework/simulator.cc) and the real-time executor both step with these,
// after compiled.settle_modes, so with the same times they compute the same bits. Nothing here
// allocates.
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

// Zero crossings of a fixed-step run: detected, not located. A function that changes sign
// between the end of one step and the end of the next fires at the end of that step.
class StepEndCrossings {
 public:
  explicit StepEndCrossings(const CompiledDiagram& compiled);

  // The functions' values at t (outputs must be current there): what the next step starts from.
  void remember(Workspace& ws, double t);
  // At the end of a step, with outputs current at t: fires (on_zero_crossing) every function
  // that changed sign since remember(), in index order, then settles the modes if any fired.
  // Returns how many fired; direction(i) then says how function i did (+1, -1 or 0).
  int fire(Workspace& ws, double t);
  int direction(int index) const { return directions_[index]; }

 private:
  const CompiledDiagram& compiled_;
  Eigen::VectorXd previous_;
  Eigen::VectorXi directions_;
};

}  // namespace rigflow
