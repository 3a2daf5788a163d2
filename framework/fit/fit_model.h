// What a fit simulates: one block of a diagram (the plant) on its own, rebuilt at each trial
// value of its fitted parameters, its inputs driven by logged columns and its outputs compared
// with logged columns (framework/fit/fit_problem.h integrates it).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "framework/block.h"
#include "framework/diagram_spec.h"
#include "framework/registry.h"

namespace rigflow::fit {

struct FitParameter {
  std::string key;   // "plant.Jm", as the user wrote it
  std::string name;  // "Jm"
  double start = 0;  // the diagram's value (or its default)
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

// One element of a port of the model block, e.g. plant.x[2].
struct PortElement {
  int port = 0;
  int element = 0;
  std::string label;  // "plant.x[2]", or "plant.V" for a port of width 1
};

class ModelBlock {
 public:
  // `block` names a block of `spec`; `registry` must outlive this.
  ModelBlock(DiagramSpec spec, const std::string& block, const BlockRegistry& registry);

  const std::string& name() const { return name_; }
  const Block& nominal() const { return *nominal_; }
  // The diagram's initial state of the block (its `initial:` or the block's own).
  const Eigen::VectorXd& initial_state() const { return initial_state_; }
  // A fit parameter for `key` ("block.param") with its start value from the diagram. Throws a
  // UserError for a key that is not a numeric parameter of this block.
  FitParameter parameter(const std::string& key) const;
  // The block built with the parameters set to `values`.
  std::unique_ptr<Block> make(const std::vector<FitParameter>& parameters, const Eigen::VectorXd& values) const;
  // "plant.x[0]" / "plant.x" → port element(s); UserError if the block has no such port.
  std::vector<PortElement> inputs(const std::string& text) const;
  std::vector<PortElement> outputs(const std::string& text) const;
  std::vector<PortElement> all_inputs() const;
  std::vector<PortElement> all_outputs() const;
  // For each output element, the state it equals (-1: none): found by setting two probe states.
  std::vector<int> measured_states(const std::vector<PortElement>& outputs) const;

 private:
  std::vector<PortElement> elements(const std::string& text, bool input) const;
  DiagramSpec spec_;
  int spec_index_ = -1;
  std::string name_;
  const BlockRegistry& registry_;
  std::unique_ptr<Block> nominal_;
  Eigen::VectorXd initial_state_;
};

}  // namespace rigflow::fit
