// What the hwio block tests share: one sample hit of a discrete hwio block on its own.
#pragma once

#include <Eigen/Core>

#include "framework/block_evaluator.h"

namespace rigflow::hwio {

// One sample hit: outputs from the previous sample, then the new sample is taken.
inline double hit(BlockEvaluator& evaluator, double input) {
  evaluator.set_input(0, Eigen::VectorXd::Constant(1, input));
  const double out = evaluator.output(0)[0];
  evaluator.update_discrete_state();
  return out;
}

}  // namespace rigflow::hwio
