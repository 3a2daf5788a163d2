#include "framework/registry.h"

#include <cmath>
#include <stdexcept>

#include "framework/signal_units.h"
#include "framework/units.h"

namespace rigflow {

BlockParameters::BlockParameters(const YAML::Node& node, std::string file, const Scope& scope,
                                 const BlockDoc& doc, std::string block_name, BuildOptions build_options)
    : node_(node), file_(std::move(file)), scope_(scope), doc_(doc), block_name_(std::move(block_name)),
      build_options_(build_options) {}

YAML::Node BlockParameters::value(const std::string& key) const {
  bool documented = false;
  for (const auto& p : doc_.parameters) documented = documented || p.name == key;
  if (!documented)
    throw std::logic_error("block type '" + doc_.type + "' reads undocumented parameter '" + key + "'");
  return node_[key];
}

bool BlockParameters::has(const std::string& key) const {
  YAML::Node v = value(key);
  return v.IsDefined() && !v.IsNull();
}

SourceLocation BlockParameters::where(const std::string& key) const {
  if (!key.empty()) {
    YAML::Node v = node_[key];
    if (v.IsDefined()) return location_of(v, file_);
  }
  return location_of(node_, file_);
}

void BlockParameters::fail(const std::string& key, const std::string& message) const {
  throw UserError(where(key), "block '" + block_name_ + "': " + message);
}

Expected BlockParameters::expected(const std::string& key) const {
  for (const auto& p : doc_.parameters)
    if (p.name == key) return {key, documented_dimension(p), "block '" + block_name_ + "': "};
  return {key, std::nullopt, ""};
}

double BlockParameters::number(const std::string& key) const {
  if (!has(key)) fail("", "missing required parameter '" + key + "'");
  return read_scalar(value(key), scope_, file_, expected(key));
}
double BlockParameters::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

int BlockParameters::integer(const std::string& key) const {
  double v = number(key);
  // Range first: casting a double outside int's range is undefined (found by the fuzzer).
  if (!(v >= -1e9 && v <= 1e9) || v != std::floor(v))
    fail(key, "'" + key + "' must be an integer between -1e9 and 1e9");
  return static_cast<int>(v);
}
int BlockParameters::integer(const std::string& key, int fallback) const {
  return has(key) ? integer(key) : fallback;
}

bool BlockParameters::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const std::string s = value(key).IsScalar() ? value(key).Scalar() : "";
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  fail(key, "'" + key + "' must be true or false");
}

std::string BlockParameters::text(const std::string& key) const {
  if (!has(key)) fail("", "missing required parameter '" + key + "'");
  YAML::Node v = value(key);
  if (!v.IsScalar()) fail(key, "'" + key + "' must be a string");
  return v.Scalar();
}
std::string BlockParameters::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

Eigen::VectorXd BlockParameters::vector(const std::string& key) const {
  if (!has(key)) fail("", "missing required parameter '" + key + "'");
  return read_vector(value(key), scope_, file_, expected(key));
}
Eigen::VectorXd BlockParameters::vector(const std::string& key, const Eigen::VectorXd& fallback) const {
  return has(key) ? vector(key) : fallback;
}

Eigen::MatrixXd BlockParameters::matrix(const std::string& key) const {
  if (!has(key)) fail("", "missing required parameter '" + key + "'");
  return read_matrix(value(key), scope_, file_, expected(key));
}
Eigen::MatrixXd BlockParameters::matrix(const std::string& key, const Eigen::MatrixXd& fallback) const {
  return has(key) ? matrix(key) : fallback;
}

void BlockParameters::require_alike(const std::vector<std::string>& keys) const {
  std::string first_key;
  Dimension first;
  for (const std::string& key : keys) {
    if (!has(key)) continue;
    YAML::Node node = value(key);
    std::string node_file = file_;
    if (node.IsScalar())
      if (const YAML::Node* named = scope_.node(node.Scalar(), &node_file)) node = *named;
    std::vector<YAML::Node> items;  // a number, or the numbers of a list
    if (node.IsScalar()) items.push_back(node);
    if (node.IsSequence())
      for (const auto& item : node) items.push_back(item);
    for (const YAML::Node& item : items) {
      if (!item.IsScalar()) continue;  // a matrix, or an error the reader reports
      const Quantity q = read_quantity(item, scope_, node_file);
      if (!q.dimension.known) continue;
      if (first_key.empty()) {
        first_key = key, first = q.dimension.dimension;
      } else if (!dimension_accepts(first, q.dimension.dimension) && !dimension_accepts(q.dimension.dimension, first)) {
        throw UserError(location_of(item, node_file), "block '" + block_name_ + "': '" + key + "' must be in the unit of '" +
                                                          first_key + "' (" + dimension_name(first) + "), but '" +
                                                          item.Scalar() + "' is " + dimension_name(q.dimension.dimension));
      }
    }
  }
}

YAML::Node BlockParameters::raw(const std::string& key) const {
  // An absent key gives a null node, not yaml-cpp's invalid one (which throws when inspected).
  YAML::Node v = value(key);
  return v.IsDefined() ? v : YAML::Node();
}

std::optional<Dimension> documented_dimension(const ParameterDoc& doc) {
  const std::string& d = doc.dimension;
  if (d.empty() || d == kInheritedDimension || d == kAnyDimension || d == kNotAQuantity) return std::nullopt;
  if (d == "1") return Dimension{};
  const std::optional<Unit> unit = parse_unit(d);
  // Documented in SI, so that a bare number in the parameter's unit is the same number in SI.
  if (!unit || unit->scale != 1.0)
    throw std::logic_error("parameter '" + doc.name + "' is documented with dimension '" + d +
                           "', which is not an SI unit, 'inherited', 'any' or 'none'");
  return unit->dimension;
}

std::string dimension_description(const ParameterDoc& doc) {
  if (doc.dimension == kInheritedDimension) return "inherited from a port";
  if (doc.dimension == kAnyDimension || doc.dimension == kNotAQuantity || doc.dimension.empty()) return doc.dimension;
  const Dimension d = *documented_dimension(doc);
  if (d.is_dimensionless()) return "dimensionless";
  std::string name = dimension_name(d);
  if (name.rfind("a quantity in ", 0) == 0) return doc.dimension;
  name = name.substr(name.find(' ') + 1);  // "a time" -> "time"
  name = name.substr(0, name.find(" or "));  // "torque or an energy" -> "torque"
  return name + " (" + doc.dimension + ")";
}

void BlockRegistry::add(BlockDoc doc, BlockFactory factory) {
  const std::string type = doc.type;
  for (const auto& p : doc.parameters) documented_dimension(p);  // refuses a malformed dimension
  for (const auto* ports : {&doc.inputs, &doc.outputs})
    for (const auto& port : *ports) check_unit_declaration(port.unit);
  if (entries_.count(type)) throw std::logic_error("block type '" + type + "' registered twice");
  entries_.emplace(type, Entry{std::move(doc), std::move(factory)});
}

const BlockDoc& BlockRegistry::doc(const std::string& type) const { return entries_.at(type).doc; }

const BlockFactory& BlockRegistry::factory(const std::string& type) const {
  return entries_.at(type).factory;
}

std::vector<std::string> BlockRegistry::types() const {
  std::vector<std::string> names;
  for (const auto& [name, entry] : entries_) names.push_back(name);
  return names;
}

const std::vector<ParameterDoc>& common_block_keys() {
  static const std::vector<ParameterDoc> keys = {
      {"type", "string", "", "the block type", kNotAQuantity},
      {"initial", "vector", "declared", "overrides the block's initial continuous state", kInheritedDimension},
      {"tunable", "list", "none", "parameters a live monitor may change while running (docs/monitor.md)",
       kNotAQuantity},
  };
  return keys;
}

}  // namespace rigflow
