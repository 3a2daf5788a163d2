// The plant route of luenberger_observer and kalman_filter: the estimator's model is a named
// plant block trimmed (with `fix`) and linearised at its operating point (x_op, u_op) in the
// design stage, then discretised by zero-order hold at the estimator's period when it is
// discrete. The measurement is y = C x + D u with the given C (and D), so the widths are known
// when the estimator is built; here they are checked against the plant.
//
// A steady turn instead of a trim: for a plant with steady turns (control::SteadyTurnPlant, e.g.
// bicycle_whipple), `fix: {turn_radius: R, forward_speed: v}` takes the model from
// control::optimal_posture_turn, as bicycle_turn_lqr's design "turn" does: the lean-steer
// subsystem x = [lean, steer, lean rate, steer rate] (C is p x 4), u = [lean torque, steer
// torque], linearised at the optimal posture (x_op) and its holding torques (u_op), with the
// rear wheel rate held. A trim cannot give it: position, heading and the wheel angles of a
// turning bicycle are never at rest, and they would make the model undetectable.
//
// The estimator then runs on deviations from the operating point: its state is x_hat - x_op, it
// subtracts u_op and y_op = C x_op + D u_op from what it reads, and adds x_op to what it outputs.
// With a given model the operating point is zero.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "blocks/control/estimator_model.h"
#include "framework/block.h"
#include "framework/design.h"

namespace rigflow {

struct OperatingModel {
  EstimatorModel model;
  Eigen::VectorXd x_op, u_op;
};

// `input_width` is the estimator's resolved width of u. Throws std::invalid_argument with a
// message naming the plant when its states or inputs do not match C, D or u, or the trim fails.
OperatingModel linearise_plant_for_estimator(const Block& plant, const EstimatorModelSettings& settings,
                                             int input_width);

// The design stage of both estimators. With the plant route they depend on the plant.
std::vector<DesignDependency> estimator_design_dependencies(const EstimatorModelSettings& settings);

// With the plant route: linearises the plant (the stage's dependency 0), designs on it with
// `design_on(op, values)`, which returns the design and fills one value per parameter slot, and
// sets those values in the block's `slots`. Without it: `given`, designed when the block was built.
template <class DesignOn, std::size_t N>
std::shared_ptr<const DesignResult> design_estimator(DesignContext& context, const EstimatorModelSettings& settings,
                                                     int input_width, const std::array<int, N>& slots,
                                                     const std::shared_ptr<const DesignResult>& given,
                                                     DesignOn design_on) {
  if (!settings.from_plant()) return given;
  const OperatingModel op = linearise_plant_for_estimator(context.dependency(0), settings, input_width);
  std::vector<Eigen::VectorXd> values;
  std::shared_ptr<const DesignResult> design = design_on(op, values);
  for (std::size_t i = 0; i < N; ++i) context.set_parameter(slots[i], std::move(values[i]));
  return design;
}

}  // namespace rigflow
