// Linearisation by numerical differentiation: central differences with a step chosen per
// variable, improved by one level of Richardson extrapolation (see docs/control.md).
//
//   dx/dt = f(x, u), y = g(x, u)  about (x0, u0):
//   A = df/dx, B = df/du, C = dg/dx, D = dg/du.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "framework/block.h"
#include "framework/compiled_diagram.h"

namespace rigflow::control {

struct LinearModel {
  Eigen::MatrixXd A, B, C, D;
  Eigen::VectorXd x0, u0, y0;
};

// One block about (x0, u0). Inputs are stacked in port order (BlockEvaluator::set_inputs) and
// outputs likewise. The block's modes are chosen once at the operating point and then held, so
// a moded block is linearised on the branch it is in. The block's widths must be resolved.
// Throws std::invalid_argument on wrongly sized x0 or u0.
LinearModel linearize_block(const Block& block, const Eigen::VectorXd& x0, const Eigen::VectorXd& u0);

// A whole compiled diagram about the continuous state x0 at time `time`.
//   inputs:  signals where an input perturbation is added, each "block" (its only output port),
//            "block.port", or "block.port[i]". The perturbation is added to the value the block
//            computes, so for a source such as `constant` it perturbs the source's value; for
//            any other block it is an additive input at that point of the diagram (the loop
//            through the block is kept). u0 is the signals' value at the operating point.
//   outputs: signals read, with the same syntax.
// The states are all continuous states of the diagram, in CompiledDiagram::state_labels()
// order. Discrete blocks hold the outputs they have at the operating point; modes are chosen at
// the operating point and held. Throws std::invalid_argument on an unknown name.
LinearModel linearize_diagram(const CompiledDiagram& compiled, const Eigen::VectorXd& x0,
                              const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                              double time = 0.0);

}  // namespace rigflow::control
