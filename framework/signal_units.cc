#include "framework/signal_units.h"

#include <sstream>
#include <stdexcept>

#include "framework/diagram.h"
#include "framework/registry.h"
#include "framework/values.h"

namespace rigflow {

namespace {

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(' ');
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(' ') - first + 1);
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) items.push_back(trimmed(item));
  return items;
}

Dimension parse_declared(const std::string& unit) {
  if (unit == "1") return dimension::kNone;
  const std::optional<Unit> parsed = parse_unit(unit);
  // Declarations are SI, like the values on the wires: "rad/s", never "deg/s".
  if (!parsed || parsed->scale != 1.0) throw std::logic_error("port unit '" + unit + "' is not an SI unit");
  return parsed->dimension;
}

bool fits_either_way(const Dimension& a, const Dimension& b) {
  return dimension_accepts(a, b) || dimension_accepts(b, a);
}

// "plant.x[1]" for element 1 of a wider port, "plant.V" for a port of one element.
std::string element_label(const Block& block, const std::string& port, int width, int element) {
  return block.name() + "." + port + (width > 1 ? "[" + std::to_string(element) + "]" : "");
}

const PortDoc* find_port(const std::vector<PortDoc>& ports, const std::string& name) {
  for (const PortDoc& port : ports)
    if (port.name == name) return &port;
  return nullptr;
}

// The dimension a block parameter was written in, one per element of a port of `width`: a
// scalar applies to all; a list gives one each. Unknown for bare numbers and other shapes.
ElementUnits parameter_units(const BlockSpec& spec, const std::string& key, int width) {
  ElementUnits units(width);
  if (!spec.node.IsMap() || !spec.node[key].IsDefined()) return units;
  const YAML::Node node = spec.node[key];
  const auto dimension_of = [&](const YAML::Node& value) -> std::optional<Dimension> {
    if (!value.IsScalar()) return std::nullopt;
    try {
      const ValueDimension d = value_dimension(value.Scalar(), *spec.scope, location_of(value, spec.file));
      return d.known ? std::optional<Dimension>(d.dimension) : std::nullopt;
    } catch (const UserError&) {
      return std::nullopt;  // a name of a vector or matrix: the block read it; its unit is not tracked
    }
  };
  if (node.IsScalar()) {
    units.assign(width, dimension_of(node));
  } else if (node.IsSequence() && static_cast<int>(node.size()) == width) {
    for (int e = 0; e < width; ++e) units[e] = dimension_of(node[e]);
  }
  return units;
}

class UnitInference {
 public:
  UnitInference(const Diagram& diagram, const std::vector<const BlockSpec*>& specs, const BlockRegistry& registry)
      : diagram_(diagram), specs_(specs), docs_(diagram.num_blocks(), nullptr), units_(diagram.num_blocks()) {
    for (int b = 0; b < diagram.num_blocks(); ++b) {
      const std::string& type = diagram.block_types()[b];
      if (registry.contains(type)) docs_[b] = &registry.doc(type);
      for (const auto& port : diagram.block(b).outputs()) {
        const PortDoc* doc = docs_[b] ? find_port(docs_[b]->outputs, port.name) : nullptr;
        units_[b].push_back(doc ? declared_units(doc->unit, port.width) : ElementUnits(port.width));
      }
    }
  }

  SignalUnits run() {
    // A worklist: a block is looked at again only when a block feeding it learnt a unit. Units
    // only ever go from unknown to known, so this ends, and the work grows with the number of
    // wires, not with its square (a pass over every block per link of a chain would).
    const int n = diagram_.num_blocks();
    std::vector<std::vector<int>> readers(n);
    for (int b = 0; b < n; ++b)
      for (int i = 0; i < static_cast<int>(diagram_.block(b).inputs().size()); ++i)
        readers[diagram_.source(b, i).block].push_back(b);
    std::vector<int> pending(n);
    std::vector<char> queued(n, 1);
    for (int b = 0; b < n; ++b) pending[b] = b;
    while (!pending.empty()) {
      const int b = pending.back();
      pending.pop_back();
      queued[b] = 0;
      if (!propagate(b)) continue;
      for (int reader : readers[b])
        if (!queued[reader]) queued[reader] = 1, pending.push_back(reader);
    }
    SignalUnits result;
    result.inputs.resize(diagram_.num_blocks());
    for (int b = 0; b < diagram_.num_blocks(); ++b) result.inputs[b] = check_inputs(b);
    result.outputs = std::move(units_);
    return result;
  }

 private:
  ElementUnits input_units(int b, int input) const {
    const SignalSource& s = diagram_.source(b, input);
    const ElementUnits& from = units_[s.block][s.port];
    return ElementUnits(from.begin() + s.offset, from.begin() + s.offset + s.width);
  }

  // Fills the unknown elements of output `port` from `proposed`; true if any changed.
  bool fill(int b, int port, const ElementUnits& proposed) {
    ElementUnits& units = units_[b][port];
    if (proposed.size() != units.size()) return false;
    bool changed = false;
    for (size_t e = 0; e < units.size(); ++e)
      if (!units[e] && proposed[e]) units[e] = proposed[e], changed = true;
    return changed;
  }

  bool propagate(int b) {
    if (!docs_[b] || docs_[b]->unit_flow == UnitFlow::kNone || static_cast<size_t>(b) >= specs_.size()) return false;
    const Block& block = diagram_.block(b);
    const int inputs = static_cast<int>(block.inputs().size()), outputs = static_cast<int>(block.outputs().size());
    std::vector<ElementUnits> in;
    for (int i = 0; i < inputs; ++i) in.push_back(input_units(b, i));
    bool changed = false;
    switch (docs_[b]->unit_flow) {
      case UnitFlow::kNone:
        break;
      case UnitFlow::kSameAsInputs:
        for (int p = 0; p < outputs; ++p) {
          ElementUnits common(units_[b][p].size());
          for (const ElementUnits& units : in)
            for (size_t e = 0; e < common.size() && units.size() == common.size(); ++e)
              if (!common[e]) common[e] = units[e];
          changed |= fill(b, p, common);
        }
        break;
      case UnitFlow::kGain: {
        const ElementUnits k = parameter_units(*specs_[b], "k", 1);
        if (!k[0] || in.empty()) break;
        ElementUnits out = in[0];
        for (auto& unit : out)
          if (unit) unit = *k[0] * *unit;
        changed |= fill(b, 0, out);
        break;
      }
      case UnitFlow::kIntegrate:
        if (!in.empty()) {
          ElementUnits out = in[0];
          for (auto& unit : out)
            if (unit) unit = *unit * dimension::kTime;
          for (int p = 0; p < outputs; ++p) changed |= fill(b, p, out);
        }
        break;
      case UnitFlow::kConcatenate: {
        ElementUnits out;
        for (const ElementUnits& units : in) out.insert(out.end(), units.begin(), units.end());
        changed |= fill(b, 0, out);
        break;
      }
      case UnitFlow::kSplit: {
        if (in.empty()) break;
        size_t at = 0;
        for (int p = 0; p < outputs && at + units_[b][p].size() <= in[0].size(); ++p) {
          const size_t width = units_[b][p].size();
          changed |= fill(b, p, ElementUnits(in[0].begin() + at, in[0].begin() + at + width));
          at += width;
        }
        break;
      }
      case UnitFlow::kSelect: {
        if (in.empty() || !specs_[b]->node["indices"].IsDefined()) break;
        Eigen::VectorXd indices;
        try {
          indices = read_vector(specs_[b]->node["indices"], *specs_[b]->scope, specs_[b]->file);
        } catch (const UserError&) {
          break;  // the block itself reported it when it was built
        }
        ElementUnits out(indices.size());
        for (Eigen::Index k = 0; k < indices.size(); ++k)
          if (indices[k] >= 0 && indices[k] < static_cast<double>(in[0].size())) out[k] = in[0][static_cast<size_t>(indices[k])];
        changed |= fill(b, 0, out);
        break;
      }
      case UnitFlow::kFromParameter:  // the first of the listed parameters written with a unit
        for (const std::string& key : split_list(docs_[b]->unit_parameter))
          for (int p = 0; p < outputs; ++p)
            changed |= fill(b, p, parameter_units(*specs_[b], key, static_cast<int>(units_[b][p].size())));
        break;
    }
    return changed;
  }

  [[noreturn]] void mismatch(int b, int input, int element, const Dimension& carried, const std::string& expectation) {
    const SignalSource& s = diagram_.source(b, input);
    const Block& from = diagram_.block(s.block);
    const auto& out = from.outputs()[s.port];
    const std::string source = element_label(from, out.name, out.width, s.offset + element);
    const SourceLocation& wire = diagram_.input_location(b, input);
    throw UserError(wire.line ? wire : diagram_.block_location(b),
                    source + " carries " + unit_symbol(carried) + ", but " + expectation);
  }

  // Returns each input's units: declared, else carried.
  std::vector<ElementUnits> check_inputs(int b) {
    std::vector<ElementUnits> units;
    const Block& block = diagram_.block(b);
    const bool alike = docs_[b] && docs_[b]->unit_flow == UnitFlow::kSameAsInputs;
    // For a block that keeps its inputs' unit (a sum): the first known unit of each element,
    // and the input it came from.
    ElementUnits seen;
    std::vector<int> seen_in;
    for (int i = 0; i < static_cast<int>(block.inputs().size()); ++i) {
      const auto& port = block.inputs()[i];
      const ElementUnits carried = input_units(b, i);
      const PortDoc* doc = docs_[b] ? find_port(docs_[b]->inputs, port.name) : nullptr;
      const ElementUnits expected = doc ? declared_units(doc->unit, port.width) : ElementUnits(port.width);
      for (int e = 0; e < port.width; ++e)
        if (carried[e] && expected[e] && !dimension_accepts(*expected[e], *carried[e]))
          mismatch(b, i, e, *carried[e],
                   element_label(block, port.name, port.width, e) + " expects " + unit_symbol(*expected[e]));
      units.push_back(expected);
      for (int e = 0; e < port.width; ++e)
        if (!units.back()[e]) units.back()[e] = carried[e];
      if (!alike) continue;
      if (seen.empty()) seen.resize(carried.size()), seen_in.assign(carried.size(), -1);
      if (seen.size() != carried.size()) continue;
      for (int e = 0; e < port.width; ++e) {
        if (!carried[e]) continue;
        if (!seen[e]) {
          seen[e] = carried[e], seen_in[e] = i;
        } else if (!fits_either_way(*seen[e], *carried[e])) {
          mismatch(b, i, e, *carried[e],
                   element_label(block, block.inputs()[seen_in[e]].name, port.width, e) + " carries " +
                       unit_symbol(*seen[e]) + ": the inputs of '" + block.name() + "' must have one unit");
        }
      }
    }
    return units;
  }

  const Diagram& diagram_;
  const std::vector<const BlockSpec*>& specs_;
  std::vector<const BlockDoc*> docs_;
  std::vector<std::vector<ElementUnits>> units_;
};

}  // namespace

ElementUnits declared_units(const std::string& unit, int width) {
  if (trimmed(unit).empty()) return ElementUnits(width);
  const std::vector<std::string> items = split_list(unit);
  if (items.size() == 1) return ElementUnits(width, parse_declared(items[0]));
  if (static_cast<int>(items.size()) != width)
    throw std::logic_error("port unit '" + unit + "' lists " + std::to_string(items.size()) + " units for " +
                           std::to_string(width) + " elements");
  ElementUnits units;
  for (const auto& item : items) units.push_back(parse_declared(item));
  return units;
}

void check_unit_declaration(const std::string& unit) {
  if (trimmed(unit).empty()) return;
  for (const auto& item : split_list(unit)) parse_declared(item);
}

std::string unit_symbol(const Dimension& d) {
  // Named SI units read better than their base units: V rather than kg*m^2/(s^3*A).
  static const std::pair<Dimension, const char*> named[] = {
      {Dimension{2, 1, -3, -1, 0}, "V"}, {Dimension{1, 1, -2, 0, 0}, "N"},    {Dimension{2, 1, -2, 0, 0}, "N*m"},
      {Dimension{2, 1, -3, 0, 0}, "W"},  {Dimension{2, 1, -3, -2, 0}, "ohm"}, {dimension::kInductance, "H"},
      {dimension::kCapacitance, "F"},    {dimension::kInertia, "kg*m^2"},
  };
  for (const auto& [dimension, symbol] : named)
    if (dimension == d) return symbol;
  // A named unit per or times a second or two (an integrated voltage is V*s, not kg*m^2/(s^2*A)).
  static const std::pair<int, const char*> per_second[] = {{1, "*s"}, {-1, "/s"}, {2, "*s^2"}, {-2, "/s^2"}};
  for (const auto& [dimension, symbol] : named)
    for (const auto& [power, suffix] : per_second)
      if (dimension * *dimension::kTime.raised_to(power) == d) return std::string(symbol) + suffix;
  return si_unit(d);
}

std::string units_text(const ElementUnits& units) {
  bool any = false, alike = true;
  for (const auto& unit : units) {
    any |= unit.has_value();
    alike &= unit.has_value() && unit == units.front();
  }
  if (!any) return "";
  if (alike) return unit_symbol(*units.front());
  std::string text;
  for (const auto& unit : units) text += (text.empty() ? "" : ", ") + (unit ? unit_symbol(*unit) : std::string("?"));
  return text;
}

SignalUnits infer_signal_units(const Diagram& diagram, const std::vector<const BlockSpec*>& specs,
                               const BlockRegistry& registry) {
  return UnitInference(diagram, specs, registry).run();
}

void check_logged_units(const Endpoint& entry, const ElementUnits& source) {
  if (entry.units.empty()) return;
  for (size_t e = 0; e < source.size(); ++e) {
    const std::string& written = entry.units.size() == 1 ? entry.units[0] : entry.units[e];
    const Dimension logged = parse_declared(written);
    const bool indexed = source.size() > 1 || entry.count >= 0;
    if (source[e] && !dimension_accepts(logged, *source[e]))
      throw UserError(entry.where, "the log entry gives " + entry.port_path() +
                                       (indexed ? "[" + std::to_string(entry.first + e) + "]" : "") + " the unit " +
                                       written + ", but it carries " + unit_symbol(*source[e]));
  }
}

}  // namespace rigflow
