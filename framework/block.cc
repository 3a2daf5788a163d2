#include "framework/block.h"

#include <stdexcept>

namespace rigflow {

int Block::input_index(const std::string& port) const {
  for (size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == port) return static_cast<int>(i);
  return -1;
}

int Block::output_index(const std::string& port) const {
  for (size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == port) return static_cast<int>(i);
  return -1;
}

int Block::parameter_index(const std::string& name) const {
  for (size_t i = 0; i < parameters_.size(); ++i)
    if (parameters_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::shared_ptr<const DesignResult> Block::design(DesignContext&) const { return nullptr; }

int Block::declare_parameter(const std::string& name, const Eigen::VectorXd& value, bool tunable) {
  if (parameter_index(name) >= 0) throw std::logic_error("parameter '" + name + "' declared twice");
  parameters_.push_back({name, value, tunable});
  return static_cast<int>(parameters_.size()) - 1;
}

Eigen::VectorXd Block::row_major(const Eigen::MatrixXd& m) {
  Eigen::VectorXd v(m.size());
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) v[r * m.cols() + c] = m(r, c);
  return v;
}

void Block::resolve_widths(const std::vector<int>& input_widths) {
  for (size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].width == kInheritedWidth) inputs_[i].width = input_widths[i];
  for (auto& out : outputs_)
    if (out.width == kInheritedWidth && !inputs_.empty()) out.width = inputs_[0].width;
}

bool Block::widths_resolved() const {
  for (const auto& p : inputs_)
    if (p.width == kInheritedWidth) return false;
  for (const auto& p : outputs_)
    if (p.width == kInheritedWidth) return false;
  return true;
}

int Block::declare_input(const std::string& name, int width) {
  if (input_index(name) >= 0) throw std::logic_error("input '" + name + "' declared twice");
  inputs_.push_back({name, width, {}});
  for (auto& row : feedthrough_) row.push_back(true);
  return static_cast<int>(inputs_.size()) - 1;
}

int Block::declare_output(const std::string& name, int width, Feedthrough feedthrough) {
  std::vector<int> inputs;
  if (feedthrough == Feedthrough::kAll)
    for (size_t i = 0; i < inputs_.size(); ++i) inputs.push_back(static_cast<int>(i));
  return declare_output(name, width, inputs);
}

int Block::declare_output(const std::string& name, int width,
                          const std::vector<int>& feedthrough_inputs) {
  if (output_index(name) >= 0) throw std::logic_error("output '" + name + "' declared twice");
  outputs_.push_back({name, width, {}});
  std::vector<bool> row(inputs_.size(), false);
  for (int i : feedthrough_inputs) row.at(i) = true;
  feedthrough_.push_back(row);
  return static_cast<int>(outputs_.size()) - 1;
}

void Block::declare_continuous_state(const Eigen::VectorXd& x0, std::vector<std::string> names) {
  initial_state_ = x0;
  if (names.empty())
    for (int i = 0; i < x0.size(); ++i) names.push_back("x" + std::to_string(i));
  state_names_ = std::move(names);
}

void Block::declare_discrete_state(const Eigen::VectorXd& x0) { initial_discrete_state_ = x0; }

void Block::declare_sample_period(double period, double offset) {
  if (!(period > 0.0)) throw std::invalid_argument("sample period must be positive");
  if (offset < 0.0 || offset >= period)
    throw std::invalid_argument("sample offset must lie in [0, period)");
  sample_period_ = period;
  sample_offset_ = offset;
}

}  // namespace rigflow
