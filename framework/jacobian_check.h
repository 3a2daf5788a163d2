// Finite-difference checks of Jacobian patterns: the dense df/dx of a whole compiled diagram, and
// each block's declaration (Block::jacobian_pattern) against what perturbing its own states and
// inputs shows. A declaration that misses an entry would make the sparse solver drop a real
// coupling; the check names the block and the entry.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "framework/compiled_diagram.h"

namespace rigflow {

// df/dx at the workspace's states and time t by forward differences (one evaluation per
// column). Restores the states; leaves outputs and derivatives at the unperturbed point.
Eigen::MatrixXd finite_difference_jacobian(const CompiledDiagram& compiled, Workspace& ws, double t);

// Every entry whose change under a perturbation exceeds this share of the value's size
// (relative to 1 + |value|) counts as a nonzero. An entry the block does not depend on changes
// not at all: the same arithmetic runs on the same numbers.
constexpr double kNonzeroThreshold = 1e-12;

// For every continuous block, perturbs each of its states and inputs in turn (at the workspace's
// current point) and returns one message per output or derivative that moved although the
// block's effective pattern (framework/jacobian_pattern.h) leaves that entry out, e.g.
// "block 'plant' (state_space): d(out[1])/d(x[0]) = 2.5 is missing from its declared Jacobian
// pattern". Empty when every declaration holds at this point. Restores the workspace.
std::vector<std::string> check_block_jacobian_patterns(const CompiledDiagram& compiled, Workspace& ws, double t);

// For every continuous block that knows its own Jacobian (Block::has_analytic_jacobian), each
// value calc_jacobian gives against the forward difference of that entry; one message per entry
// where they differ by more than `tolerance` * (1 + |value|), naming the block and the entry.
std::vector<std::string> check_block_analytic_jacobians(const CompiledDiagram& compiled, Workspace& ws, double t,
                                                        double tolerance = 1e-5);

}  // namespace rigflow
