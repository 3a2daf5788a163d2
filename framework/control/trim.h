// Trimming: the equilibrium of a block with some of its states and inputs fixed.
//
//   Find the unknown states and inputs such that dx/dt = f(x, u) = 0.
//
// Solved with SUNDIALS KINSOL (inexact Newton with a line search, dense direct linear solver,
// Jacobian by KINSOL's difference quotients); see docs/control.md.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "framework/block.h"

namespace rigflow::control {

struct TrimResult {
  Eigen::VectorXd x, u, y;  // states, stacked inputs, stacked outputs at the equilibrium
  double residual = 0;      // max |dx/dt| at the solution
  int iterations = 0;       // Newton iterations
};

// `fixed`: names of states (block.state_names()) or inputs ("port" for a width-1 port, or
// "port[i]") with their values in SI. The unknowns are the remaining states and inputs, the
// equations are dx/dt = 0; the problem must be square, else std::invalid_argument saying how
// many values to fix. x_guess and u_guess give the starting point (and the fixed values are
// overwritten into them). Throws std::invalid_argument on an unknown name, and
// std::runtime_error when KINSOL does not converge (with KINSOL's reason).
TrimResult trim_block(const Block& block, const std::vector<std::pair<std::string, double>>& fixed,
                      const Eigen::VectorXd& x_guess, const Eigen::VectorXd& u_guess);

}  // namespace rigflow::control
