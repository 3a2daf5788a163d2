#include "blocks/control/estimator_plant.h"

#include <stdexcept>
#include <string>

#include "framework/control/c2d.h"
#include "framework/control/linearize.h"
#include "framework/control/trim.h"

namespace rigflow {

namespace {

// Appends a state b_j with b_j' = 0 per listed row of C (estimator_model.h); its operating value is 0.
void augment_bias_states(const std::vector<int>& rows, EstimatorModel& model, Eigen::VectorXd& x_op) {
  if (rows.empty()) return;
  const Eigen::Index n = model.A.rows(), nb = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + nb, n + nb), B = Eigen::MatrixXd::Zero(n + nb, model.B.cols());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(model.C.rows(), n + nb);
  A.topLeftCorner(n, n) = model.A;
  B.topRows(n) = model.B;
  C.leftCols(n) = model.C;
  for (Eigen::Index j = 0; j < nb; ++j) C(rows[j], n + j) = 1.0;
  model.A = A;
  model.B = B;
  model.C = C;
  x_op.conservativeResize(n + nb);
  x_op.tail(nb).setZero();
}

}  // namespace

OperatingModel linearise_plant_for_estimator(const Block& plant, const EstimatorModelSettings& s, int input_width) {
  const std::string name = "plant '" + s.plant + "'";
  const int n = plant.num_states();
  if (n == 0) throw std::invalid_argument("'plant': block '" + s.plant + "' has no continuous state");
  if (s.C.cols() != n)
    throw std::invalid_argument("'C' has " + std::to_string(s.C.cols()) + " columns but " + name + " has " +
                                std::to_string(n) + " states (C is p x n, n the plant's states)");
  int plant_inputs = 0;
  for (const auto& port : plant.inputs()) plant_inputs += port.width;
  if (input_width != plant_inputs)
    throw std::invalid_argument("input 'u' has width " + std::to_string(input_width) + " but " + name + " has " +
                                std::to_string(plant_inputs) + " inputs");
  OperatingModel result;
  result.x_op = s.x_op.size() > 0 ? s.x_op : Eigen::VectorXd::Zero(n);
  result.u_op = s.u_op.size() > 0 ? s.u_op : Eigen::VectorXd::Zero(plant_inputs);
  if (!s.fix.empty()) {
    try {
      const control::TrimResult trim = control::trim_block(plant, s.fix, result.x_op, result.u_op);
      result.x_op = trim.x;
      result.u_op = trim.u;
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument("trimming " + name + " failed: " + e.what());
    }
  }
  const control::LinearModel linear = control::linearize_block(plant, result.x_op, result.u_op);
  EstimatorModel& model = result.model;
  model.A = linear.A;
  model.B = linear.B;
  model.C = s.C;
  model.D = s.D.size() > 0 ? s.D : Eigen::MatrixXd::Zero(s.C.rows(), plant_inputs);
  model.sample_period = s.sample_period;
  augment_bias_states(s.bias_on, model, result.x_op);
  if (s.sample_period > 0) {
    const control::StateSpaceModel zoh = control::c2d({model.A, model.B, {}, {}}, s.sample_period);
    model.A = zoh.A;
    model.B = zoh.B;
  }
  return result;
}

std::vector<DesignDependency> estimator_design_dependencies(const EstimatorModelSettings& settings) {
  if (!settings.from_plant()) return {};
  return {{"plant", settings.plant}};
}

}  // namespace rigflow
