// Reading numbers out of YAML: plain numbers, expressions over the diagram's named parameters
// (evaluated by muParser), and quantities with units ("-20 deg"), always returned in SI.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <map>
#include <string>

#include "framework/error.h"

namespace rigflow {

// The location of a YAML node in `file`.
SourceLocation location_of(const YAML::Node& node, const std::string& file);

// Named values visible to expressions: the diagram's `parameters:` section (and, inside a
// subsystem, the values it was instantiated with). Scalars become expression variables;
// vectors and matrices may be used by name where a vector or matrix is expected.
class Scope {
 public:
  void set_scalar(const std::string& name, double value) { scalars_[name] = value; }
  void set_node(const std::string& name, YAML::Node node, std::string file) {
    nodes_[name] = {std::move(node), std::move(file)};
  }
  const std::map<std::string, double>& scalars() const { return scalars_; }
  // A non-scalar parameter called `name`, or an undefined node.
  const YAML::Node* node(const std::string& name, std::string* file) const;

 private:
  std::map<std::string, double> scalars_;
  std::map<std::string, std::pair<YAML::Node, std::string>> nodes_;
};

// Evaluates "2*tau", "-20 deg", "1e-9", "pi/10". Throws UserError at `where` on failure,
// on an unknown unit or name, and on a result that is not finite.
double evaluate_scalar(const std::string& text, const Scope& scope, const SourceLocation& where);

// Reads a YAML scalar node as a number in SI.
double read_scalar(const YAML::Node& node, const Scope& scope, const std::string& file);
// A scalar or a flat sequence of scalars.
Eigen::VectorXd read_vector(const YAML::Node& node, const Scope& scope, const std::string& file);
// A sequence of rows (each a sequence), a flat sequence (one row), or a scalar (1x1).
Eigen::MatrixXd read_matrix(const YAML::Node& node, const Scope& scope, const std::string& file);

}  // namespace rigflow
