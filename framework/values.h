// Reading numbers out of YAML: plain numbers, expressions over the diagram's named parameters
// (evaluated by muParser), and quantities with units ("-20 deg", "-20deg"), always returned in
// SI, with the dimension they carry checked against the one the reader expects.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>

#include "framework/error.h"
#include "framework/expression_dimension.h"

namespace rigflow {

// The location of a YAML node in `file`.
SourceLocation location_of(const YAML::Node& node, const std::string& file);

// Named values visible to expressions: the diagram's `parameters:` section (and, inside a
// subsystem, the values it was instantiated with). Scalars become expression variables;
// vectors and matrices may be used by name where a vector or matrix is expected.
class Scope {
 public:
  // A bare number: SI of whatever a reader expects.
  void set_scalar(const std::string& name, double value) {
    scalars_[name] = value;
    dimensions_.erase(name);
  }
  // A value and what it measures, when it was written with a unit (`tau: 0.5 s`).
  void set_scalar(const std::string& name, double value, const ValueDimension& dimension) {
    set_scalar(name, value);
    if (dimension.known) dimensions_[name] = dimension.dimension;
  }
  // The dimension of scalar `name`; nullopt for a bare number or an unknown name.
  std::optional<Dimension> dimension(const std::string& name) const {
    auto it = dimensions_.find(name);
    return it == dimensions_.end() ? std::nullopt : std::optional<Dimension>(it->second);
  }
  void set_node(const std::string& name, YAML::Node node, std::string file) {
    nodes_[name] = {std::move(node), std::move(file)};
  }
  const std::map<std::string, double>& scalars() const { return scalars_; }
  // A non-scalar parameter called `name`, or an undefined node.
  const YAML::Node* node(const std::string& name, std::string* file) const;

 private:
  std::map<std::string, double> scalars_;
  std::map<std::string, Dimension> dimensions_;  // the scalars written with a unit
  std::map<std::string, std::pair<YAML::Node, std::string>> nodes_;
};

struct Quantity {
  double value = 0;  // SI
  ValueDimension dimension;
};

// Evaluates "2*tau", "-20 deg", "-20deg", "1e-9", "pi/10": an expression, optionally followed by
// a unit (after a space, or straight after a digit or ')'). Throws UserError at `where` on
// failure, on an unknown unit or name, on mixed dimensions and on a result that is not finite.
Quantity evaluate_quantity(const std::string& text, const Scope& scope, const SourceLocation& where);
double evaluate_scalar(const std::string& text, const Scope& scope, const SourceLocation& where);
// What `text` measures, without evaluating it (only the exponents of quantities with a unit).
ValueDimension value_dimension(const std::string& text, const Scope& scope, const SourceLocation& where);

// What a value read for `key` must measure; no dimension: anything (a mix such as a gain
// matrix, or the unit of a port, which is not known here). `context` starts the message
// ("block 'u': ").
struct Expected {
  std::string key;
  std::optional<Dimension> dimension;
  std::string context;
};

// Throws UserError at `where`: "'t_end' is a time, but '5 deg' is an angle" when a value that
// carries a unit does not fit the expected dimension (dimension_accepts). Bare numbers fit all.
void check_dimension(const Quantity& quantity, const Expected& expected, const std::string& text,
                     const SourceLocation& where);

// Reads a YAML scalar node as a number in SI.
Quantity read_quantity(const YAML::Node& node, const Scope& scope, const std::string& file);
double read_scalar(const YAML::Node& node, const Scope& scope, const std::string& file);
double read_scalar(const YAML::Node& node, const Scope& scope, const std::string& file, const Expected& expected);
// A scalar or a flat sequence of scalars, each checked against `expected`.
Eigen::VectorXd read_vector(const YAML::Node& node, const Scope& scope, const std::string& file,
                            const Expected& expected = {});
// A sequence of rows (each a sequence), a flat sequence (one row), or a scalar (1x1).
Eigen::MatrixXd read_matrix(const YAML::Node& node, const Scope& scope, const std::string& file,
                            const Expected& expected = {});

// A number as a message shows it: six significant digits, no trailing zeros ("1", "0.25", "1e-06").
std::string number_text(double value);

}  // namespace rigflow
