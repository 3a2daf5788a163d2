#include "framework/tunable.h"

#include <algorithm>
#include <cmath>

#include "framework/diagram.h"
#include "framework/values.h"

namespace rigflow {
namespace {

// Documented types a value can be tuned in: numbers, vectors, matrices (not strings, flags,
// mappings or integer counts, which shape the block).
bool numeric_type(const std::string& type) {
  for (const char* prefix : {"number", "vector", "matrix", "row"})
    if (type.rfind(prefix, 0) == 0) return true;
  return false;
}

}  // namespace

std::vector<TunableMark> read_tunables(const BlockSpec& spec, const BlockDoc& doc, const Diagram& diagram, int index) {
  const Block& block = diagram.block(index);
  std::vector<TunableMark> marks;
  const YAML::Node list = spec.node["tunable"];
  if (!list.IsDefined() || list.IsNull()) return marks;
  const auto fail = [&](const YAML::Node& at, const std::string& message) {
    throw UserError(location_of(at, spec.file), "block '" + spec.name + "': " + message);
  };
  if (!list.IsSequence()) fail(list, "'tunable' must be a list of parameter names, e.g. [k] or [{k: [0, 10]}]");
  std::vector<std::string> documented;
  for (const auto& p : doc.parameters) documented.push_back(p.name);
  std::vector<int> offered;  // indices into block.declared_parameters()
  std::vector<std::string> offered_names;
  for (size_t p = 0; p < block.declared_parameters().size(); ++p)
    if (block.declared_parameters()[p].tunable) {
      offered.push_back(static_cast<int>(p));
      offered_names.push_back(block.declared_parameters()[p].name);
    }
  const std::string offered_text = offered_names.empty() ? std::string("none") : [&] {
    std::string text;
    for (const auto& name : offered_names) text += (text.empty() ? "" : ", ") + name;
    return text;
  }();
  for (std::size_t e = 0; e < list.size(); ++e) {
    const YAML::Node entry = list[e];
    YAML::Node name_node, range;
    if (entry.IsScalar()) {
      name_node = entry;
    } else if (entry.IsMap() && entry.size() == 1) {
      name_node = entry.begin()->first;
      range = entry.begin()->second;
    } else {
      fail(entry, "a 'tunable' entry is a parameter name or {name: [min, max]}");
    }
    const std::string name = name_node.Scalar();
    const auto described = std::find_if(doc.parameters.begin(), doc.parameters.end(),
                                        [&](const ParameterDoc& p) { return p.name == name; });
    if (described == doc.parameters.end())
      fail(name_node, "'tunable' names '" + name + "', which is not a parameter of " + doc.type +
                          did_you_mean(name, documented));
    if (!numeric_type(described->type))
      fail(name_node, "'tunable' names '" + name + "', which is not numeric (" + described->type +
                          "); only numbers, vectors and matrices can be tuned");
    const auto found = std::find(offered_names.begin(), offered_names.end(), name);
    if (found == offered_names.end())
      fail(name_node, "parameter '" + name + "' of " + doc.type + " cannot be changed while running (tunable: " +
                          offered_text + ")");
    for (const auto& previous : marks)
      if (previous.label == spec.name + "." + name) fail(name_node, "'" + name + "' is listed twice in 'tunable'");
    TunableMark mark;
    mark.block = index;
    mark.parameter = offered[found - offered_names.begin()];
    mark.label = spec.name + "." + name;
    const Eigen::VectorXd& current = diagram.parameter_values(index)[mark.parameter];
    mark.size = static_cast<int>(current.size());
    mark.where = location_of(name_node, spec.file);
    double low = 0, high = 0;
    const bool ranged = range.IsDefined() && !range.IsNull();
    if (ranged) {
      if (!range.IsSequence() || range.size() != 2) fail(range, "the range of '" + name + "' must be [min, max]");
      // The range is in the parameter's own dimension.
      const Expected expected{name, documented_dimension(*described), "block '" + spec.name + "': "};
      low = read_scalar(range[0], *spec.scope, spec.file, expected);
      high = read_scalar(range[1], *spec.scope, spec.file, expected);
      if (!(low < high)) fail(range, "the range of '" + name + "' must have min < max");
    }
    for (int i = 0; i < mark.size; ++i) {
      const double value = current[i];
      mark.initial.push_back(value);
      if (ranged) {
        if (value < low || value > high)
          fail(range, "'" + name + "'" + (mark.size > 1 ? "[" + std::to_string(i) + "]" : std::string()) + " = " +
                          std::to_string(value) + " lies outside its range");
        mark.min.push_back(low);
        mark.max.push_back(high);
      } else if (value == 0.0) {
        mark.min.push_back(-1.0);
        mark.max.push_back(1.0);
      } else {
        mark.min.push_back(std::min(0.0, 2.0 * value));
        mark.max.push_back(std::max(0.0, 2.0 * value));
      }
    }
    marks.push_back(std::move(mark));
  }
  return marks;
}

}  // namespace rigflow
