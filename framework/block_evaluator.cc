#include "framework/block_evaluator.h"

#include <stdexcept>

namespace rigflow {

BlockEvaluator::BlockEvaluator(const Block& block) : block_(block) {
  if (!block.widths_resolved()) throw std::logic_error("BlockEvaluator: widths of '" + block.name() + "' unresolved");
  int at = 0;
  for (const auto& port : block.inputs()) {
    offsets_.push_back(at);
    at += port.width;
  }
  total_input_width_ = at;
  for (const auto& port : block.outputs()) {
    offsets_.push_back(at);
    at += port.width;
  }
  total_output_width_ = at - total_input_width_;
  layout_.input_offsets = offsets_.data();
  layout_.output_offsets = offsets_.data() + block.inputs().size();
  signals_ = Eigen::VectorXd::Zero(at);
  states_ = block.initial_state();
  derivatives_ = Eigen::VectorXd::Zero(block.num_states());
  discrete_states_ = block.initial_discrete_state();
  zero_crossings_ = Eigen::VectorXd::Zero(block.num_zero_crossings());
  modes_ = Eigen::VectorXi::Zero(block.num_modes());
  std::vector<Eigen::VectorXd> values;
  int parameters_at = 0;
  for (const auto& p : block.declared_parameters()) {
    parameter_offsets_.push_back(parameters_at);
    parameters_at += static_cast<int>(p.value.size());
    values.push_back(p.value);
  }
  parameters_ = Eigen::VectorXd::Zero(parameters_at);
  for (size_t p = 0; p < values.size(); ++p) parameters_.segment(parameter_offsets_[p], values[p].size()) = values[p];
  layout_.parameter_offsets = parameter_offsets_.data();
  layout_.block_index = 0;
  scratch_ = block.make_scratch(values);
  scratch_pointer_ = scratch_.get();
  frame_ = {0.0,         signals_.data(),        states_.data(), derivatives_.data(), discrete_states_.data(),
            modes_.data(), zero_crossings_.data(), parameters_.data(), &scratch_pointer_};
}

void BlockEvaluator::set_input(int port, const Eigen::VectorXd& value) {
  if (value.size() != block_.inputs().at(port).width)
    throw std::invalid_argument("input " + block_.inputs()[port].name + " has width " +
                                std::to_string(block_.inputs()[port].width));
  signals_.segment(layout_.input_offsets[port], value.size()) = value;
}

void BlockEvaluator::set_inputs(const Eigen::VectorXd& stacked) {
  if (stacked.size() != total_input_width_) throw std::invalid_argument("wrong stacked input width");
  signals_.head(total_input_width_) = stacked;
}

void BlockEvaluator::set_state(const Eigen::VectorXd& x) {
  if (x.size() != states_.size()) throw std::invalid_argument("wrong state width");
  states_ = x;
}

void BlockEvaluator::set_discrete_state(const Eigen::VectorXd& xd) {
  if (xd.size() != discrete_states_.size()) throw std::invalid_argument("wrong discrete state width");
  discrete_states_ = xd;
}

Eigen::VectorXd BlockEvaluator::outputs() {
  block_.calc_outputs(context());
  return signals_.tail(total_output_width_);
}

Eigen::VectorXd BlockEvaluator::output(int port) {
  block_.calc_outputs(context());
  return signals_.segment(layout_.output_offsets[port], block_.outputs().at(port).width);
}

Eigen::VectorXd BlockEvaluator::derivatives() {
  block_.calc_outputs(context());
  block_.calc_derivatives(context());
  return derivatives_;
}

Eigen::VectorXd BlockEvaluator::zero_crossings() {
  block_.calc_outputs(context());
  block_.calc_zero_crossings(context());
  return zero_crossings_;
}

void BlockEvaluator::update_modes() {
  block_.calc_outputs(context());
  block_.update_modes(context());
}

void BlockEvaluator::update_discrete_state() {
  block_.calc_outputs(context());
  block_.update_discrete_state(context());
}

void BlockEvaluator::fire_zero_crossing(int index, int direction) {
  block_.on_zero_crossing(context(), index, direction);
}

}  // namespace rigflow
