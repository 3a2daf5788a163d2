// The plant route of luenberger_observer and kalman_filter: the estimator's model is a named
// plant block trimmed (with `fix`) and linearised at its operating point (x_op, u_op) in the
// design stage, then discretised by zero-order hold at the estimator's period when it is
// discrete. The measurement is y = C x + D u with the given C (and D), so the widths are known
// when the estimator is built; here they are checked against the plant.
//
// The estimator then runs on deviations from the operating point: its state is x_hat - x_op, it
// subtracts u_op and y_op = C x_op + D u_op from what it reads, and adds x_op to what it outputs.
// With a given model the operating point is zero.
#pragma once

#include <Eigen/Core>

#include "blocks/control/estimator_model.h"
#include "framework/block.h"

namespace rigflow {

struct OperatingModel {
  EstimatorModel model;
  Eigen::VectorXd x_op, u_op;
};

// `input_width` is the estimator's resolved width of u. Throws std::invalid_argument with a
// message naming the plant when its states or inputs do not match C, D or u, or the trim fails.
OperatingModel linearise_plant_for_estimator(const Block& plant, const EstimatorModelSettings& settings,
                                             int input_width);

}  // namespace rigflow
