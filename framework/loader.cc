#include "framework/loader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "framework/simulation_section.h"
#include "framework/units.h"
#include "framework/yaml_reader.h"

namespace rigflow {

namespace {

const std::vector<std::string> kTopLevelKeys = {"rigflow", "name", "description", "parameters",
                                                "blocks", "wires", "log", "simulation"};
const std::vector<std::string> kSubsystemFileKeys = {"rigflow", "name", "description", "parameters",
                                                     "ports", "blocks", "wires"};
const std::vector<std::string> kSubsystemBlockKeys = {"type", "file", "parameters", "ports",
                                                      "blocks", "wires"};

bool valid_name(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Limits on expansion that keep a hostile file from taking unbounded time, memory or stack (the
// file itself is held to the limits of the reader, yaml_reader.h).
constexpr size_t kMaxBlocks = 100000;       // after expanding subsystems and aliases
constexpr size_t kMaxWiresOrPorts = 1000000;
constexpr int kMaxSubsystemDepth = 32;

// The dimension the file writes a parameter in, or nullopt when it is bare, not a scalar, or
// cannot be evaluated (a --set override replaces it, so it need not be).
std::optional<Dimension> dimension_in_file(const YAML::Node& node, const std::string& file, const Scope& scope) {
  if (!node.IsScalar()) return std::nullopt;
  try {
    const Quantity quantity = read_quantity(node, scope, file);
    if (quantity.dimension.known) return quantity.dimension.dimension;
  } catch (const UserError&) {
  }
  return std::nullopt;
}

// The dimension a value replacing a declared one ends up with: the declared one, after checking
// that the value fits it.
ValueDimension fitted(const Quantity& given, const std::optional<Dimension>& declared, const Expected& expected,
                      const std::string& text, const SourceLocation& where) {
  if (!declared) return given.dimension;
  check_dimension(given, expected, text, where);
  return {*declared, true};
}

// Reads the blocks, wires and log of a diagram and its subsystems into a DiagramSpec. A mistake
// that leaves the rest readable is noted in `errors` and the item left out (a block's name goes
// to spec.refused_blocks, so that its wires are not reported again); a limit on the file's size
// stops the reading.
class Expander {
 public:
  Expander(DiagramSpec& spec, ErrorList& errors) : spec_(spec), errors_(errors) {}

  // Reads the parameters section into `scope` (each entry may use the ones before it). A value
  // given for a name `declared` with a unit (a --set override, a subsystem instance's value for
  // its file's default) must fit that dimension, and a bare one takes it on.
  void read_parameters(const YAML::Node& params, const std::string& file, Scope& scope,
                       const std::map<std::string, std::string>& overrides, const Scope* declared = nullptr,
                       const std::string& context = "") {
    if (!params.IsDefined() || params.IsNull()) return;
    if (!params.IsMap()) throw UserError(location_of(params, file), "'parameters' must be a mapping of name: value");
    for (auto it = params.begin(); it != params.end(); ++it) {
      const std::string name = it->first.Scalar();
      if (!valid_name(name))
        throw UserError(location_of(it->first, file), "invalid parameter name '" + name + "'");
      auto over = overrides.find(name);
      if (over != overrides.end()) {
        try {
          Quantity given = evaluate_quantity(over->second, scope, {});
          const std::optional<Dimension> in_file = dimension_in_file(it->second, file, scope);
          given.dimension = fitted(given, in_file, {name, in_file, ""}, over->second, {});
          scope.set_scalar(name, given.value, given.dimension);
        } catch (const UserError& e) {
          throw UserError("--set " + name + ": " + e.message());
        }
      } else if (it->second.IsScalar()) {
        Quantity given = read_quantity(it->second, scope, file);
        const std::optional<Dimension> before = declared ? declared->dimension(name) : std::nullopt;
        given.dimension = fitted(given, before, {name, before, context}, it->second.Scalar(),
                                 location_of(it->second, file));
        scope.set_scalar(name, given.value, given.dimension);
      } else {
        scope.set_node(name, it->second, file);
      }
    }
  }

  // Expands the blocks and wires of one (sub)diagram under `prefix` ("" at top level).
  void expand(const YAML::Node& root, const std::string& file, const std::string& prefix,
              std::shared_ptr<Scope> scope, std::vector<std::string>& file_stack) {
    const YAML::Node blocks = root["blocks"];
    // Without blocks every wire would only repeat the error: they are not read.
    if (!blocks.IsDefined() || blocks.IsNull())
      return errors_.note(UserError(location_of(root, file), "the diagram has no 'blocks' section"));
    if (!blocks.IsMap())
      return errors_.note(UserError(location_of(blocks, file), "'blocks' must be a mapping of name: {type: ...}"));
    std::set<std::string> local_names;
    for (auto it = blocks.begin(); it != blocks.end(); ++it) {
      const std::string local = it->first.Scalar();
      const SourceLocation where = location_of(it->first, file);
      if (!local_names.insert(local).second) {  // the first keeps the name: its wires are checked
        errors_.note(UserError(where, "block name '" + local + "' is used twice"));
        continue;
      }
      // A block that fails is left out whole: a subsystem's part-expanded contents go too.
      const size_t blocks_before = spec_.blocks.size(), ports_before = spec_.pass_throughs.size(),
                   wires_before = spec_.wires.size();
      if (!errors_.attempt([&] { expand_block(local, it->second, file, prefix, where, scope, file_stack); })) {
        spec_.blocks.resize(blocks_before);
        spec_.pass_throughs.resize(ports_before);
        spec_.wires.resize(wires_before);
        spec_.refused_blocks.insert(prefix + local);
      }
    }
    read_wires(root["wires"], file, prefix);
  }

  void read_log(const YAML::Node& log, const std::string& file) {
    if (!log.IsDefined() || log.IsNull()) return;
    if (!log.IsSequence())
      return errors_.note(UserError(location_of(log, file), "'log' must be a list of block.port"));
    for (const auto& item : log) errors_.attempt([&] { spec_.log.push_back(read_log_entry(item, file)); });
  }

  static Endpoint read_log_entry(const YAML::Node& item, const std::string& file) {
    if (item.IsMap() && item.size() == 1) {  // {block.port: unit} or {block.port: [unit, ...]}
      const auto entry = item.begin();
      if (!entry->first.IsScalar()) throw UserError(location_of(item, file), "expected block.port");
      Endpoint e = parse_endpoint(entry->first.Scalar(), location_of(entry->first, file), false);
      e.units = read_log_units(entry->second, file);
      return e;
    }
    if (!item.IsScalar()) throw UserError(location_of(item, file), "expected block.port or {block.port: unit}");
    return parse_endpoint(item.Scalar(), location_of(item, file), false);
  }

  // The units of a logged signal label its values, which are SI: "rad/s", not "deg/s".
  static std::vector<std::string> read_log_units(const YAML::Node& node, const std::string& file) {
    std::vector<std::string> units;
    const auto read = [&](const YAML::Node& u) {
      if (!u.IsScalar() || u.Scalar().empty()) throw UserError(location_of(u, file), "expected a unit such as rad/s");
      const std::string text = u.Scalar();
      const auto scale = text == "1" ? std::optional<double>(1.0) : unit_scale(text);
      if (!scale) throw UserError(location_of(u, file), "unknown unit '" + text + "'");
      if (*scale != 1.0)
        throw UserError(location_of(u, file), "'" + text + "' is not an SI unit: logged values are SI (e.g. rad/s, not deg/s)");
      units.push_back(text);
    };
    if (node.IsSequence()) {
      for (const auto& u : node) read(u);
    } else {
      read(node);
    }
    if (units.empty()) throw UserError(location_of(node, file), "expected a unit or a list of units");
    return units;
  }

 private:
  void expand_block(const std::string& local, const YAML::Node& body, const std::string& file,
                    const std::string& prefix, const SourceLocation& where, const std::shared_ptr<Scope>& scope,
                    std::vector<std::string>& file_stack) {
    if (!valid_name(local))
      throw UserError(where, "invalid block name '" + local + "': use letters, digits and '_', starting with a letter");
    if (!body.IsMap()) throw UserError(location_of(body, file), "block '" + local + "' must be a mapping with a 'type'");
    const YAML::Node type = body["type"];
    if (!type.IsDefined() || !type.IsScalar()) throw UserError(where, "block '" + local + "' has no 'type'");
    const std::string full = prefix + local;
    if (++expanded_blocks_ > kMaxBlocks)
      errors_.stop(UserError(where, "the diagram expands to more than " + std::to_string(kMaxBlocks) +
                                " blocks (is an alias repeating a large part of it?)"));
    if (type.Scalar() == "subsystem") {
      expand_subsystem(body, file, full, scope, file_stack);
    } else {
      spec_.blocks.push_back({full, type.Scalar(), body, file, where, scope});
    }
  }

  void expand_subsystem(const YAML::Node& body, const std::string& file, const std::string& full,
                        const std::shared_ptr<Scope>& outer_scope, std::vector<std::string>& file_stack) {
    check_keys(body, kSubsystemBlockKeys, file, "subsystem '" + full + "'");
    // An alias inside its own anchor makes a subsystem contain itself.
    if (std::count(full.begin(), full.end(), '/') >= kMaxSubsystemDepth)
      throw UserError(location_of(body, file), "subsystems nested more than " + std::to_string(kMaxSubsystemDepth) +
                                                   " deep (does one contain itself through an alias?)");
    YAML::Node definition = body;
    std::string definition_file = file;
    if (body["file"].IsDefined()) {
      const SourceLocation where = location_of(body["file"], file);
      std::filesystem::path path = std::filesystem::path(file).parent_path() / body["file"].Scalar();
      definition_file = path.lexically_normal().string();
      if (std::find(file_stack.begin(), file_stack.end(), definition_file) != file_stack.end())
        throw UserError(where, "subsystem file '" + definition_file + "' includes itself");
      // reset() rebinds `definition`; plain assignment would overwrite the node it shares with
      // `body`, replacing this instance's own keys (its parameters) with the file's.
      definition.reset(parse_yaml_text(read_yaml_file_text(definition_file, YamlFileKind::kDiagram, where),
                                       definition_file, YamlFileKind::kDiagram));
      if (!definition.IsMap())
        throw UserError(location_of(definition, definition_file), "a subsystem file must be a mapping");
      check_keys(definition, kSubsystemFileKeys, definition_file, "subsystem file");
    }
    // The subsystem's scope: its own defaults, then the values this instance passes in.
    auto scope = std::make_shared<Scope>(*outer_scope);
    if (body["file"].IsDefined()) {
      read_parameters(definition["parameters"], definition_file, *scope, {});
      // An instance may only set the parameters the file declares: a misspelt one would
      // otherwise be silently ignored and the default used.
      const YAML::Node declared = definition["parameters"];
      const YAML::Node given = body["parameters"];
      if (given.IsDefined() && given.IsMap()) {  // (a missing key gives an invalid node: test IsDefined first)
        std::vector<std::string> names;
        if (declared.IsDefined() && declared.IsMap())
          for (auto it = declared.begin(); it != declared.end(); ++it) names.push_back(it->first.Scalar());
        for (auto it = given.begin(); it != given.end(); ++it)
          if (std::find(names.begin(), names.end(), it->first.Scalar()) == names.end())
            throw UserError(location_of(it->first, file), "subsystem '" + full + "': " + definition_file +
                                                              " declares no parameter '" + it->first.Scalar() + "'" +
                                                              did_you_mean(it->first.Scalar(), names));
      }
    }
    const Scope defaults = *scope;
    read_parameters(body["parameters"], file, *scope, {}, &defaults, "subsystem '" + full + "': ");

    const YAML::Node ports = definition["ports"];
    if (!ports.IsDefined() || !ports.IsMap())
      throw UserError(location_of(definition, definition_file),
                      "subsystem '" + full + "' needs 'ports: {inputs: [...], outputs: [...]}'");
    check_keys(ports, {"inputs", "outputs"}, definition_file, "subsystem ports");
    std::set<std::string> port_names;
    for (const char* direction : {"inputs", "outputs"}) {
      const YAML::Node list = ports[direction];
      if (!list.IsDefined() || list.IsNull()) continue;
      if (!list.IsSequence()) throw UserError(location_of(list, definition_file), "expected a list of port names");
      for (const auto& port : list) {
        if (!valid_name(port.Scalar()))
          throw UserError(location_of(port, definition_file), "invalid port name '" + port.Scalar() + "'");
        if (!port_names.insert(port.Scalar()).second)
          throw UserError(location_of(port, definition_file), "port '" + port.Scalar() + "' declared twice");
        spec_.pass_throughs.push_back({full, port.Scalar(), std::string(direction) == "inputs",
                                       location_of(port, definition_file)});
        if (spec_.pass_throughs.size() > kMaxWiresOrPorts)
          errors_.stop(UserError(location_of(port, definition_file), "the diagram expands to more than " +
                                                                 std::to_string(kMaxWiresOrPorts) + " subsystem ports"));
      }
    }
    file_stack.push_back(definition_file);
    expand(definition, definition_file, full + "/", scope, file_stack);
    file_stack.pop_back();
  }

  void read_wires(const YAML::Node& wires, const std::string& file, const std::string& prefix) {
    if (!wires.IsDefined() || wires.IsNull()) return;
    if (!wires.IsSequence())
      return errors_.note(UserError(location_of(wires, file), "'wires' must be a list of \"a.out -> b.in\""));
    for (const auto& wire : wires) {
      errors_.attempt([&] { spec_.wires.push_back(read_wire(wire, file, prefix)); });
      if (spec_.wires.size() > kMaxWiresOrPorts)
        errors_.stop(UserError(location_of(wire, file), "the diagram expands to more than " +
                                                    std::to_string(kMaxWiresOrPorts) + " wires"));
    }
  }

  static WireSpec read_wire(const YAML::Node& wire, const std::string& file, const std::string& prefix) {
    const SourceLocation where = location_of(wire, file);
    if (!wire.IsScalar()) throw UserError(where, "a wire is written \"source.port -> destination.port\"");
    const std::string text = wire.Scalar();
    const size_t arrow = text.find("->");
    if (arrow == std::string::npos || text.find("->", arrow + 2) != std::string::npos)
      throw UserError(where, "a wire is written \"source.port -> destination.port\", got '" + text + "'");
    SourceLocation to_where = where;
    // Point at the destination itself, past the arrow and the spaces after it.
    const size_t destination = text.find_first_not_of(" \t", arrow + 2);
    to_where.column += static_cast<int>(destination == std::string::npos ? arrow + 2 : destination);
    const bool inside_subsystem = !prefix.empty();
    Endpoint from = parse_endpoint(text.substr(0, arrow), where, inside_subsystem);
    Endpoint to = parse_endpoint(text.substr(arrow + 2), to_where, inside_subsystem);
    // Within a subsystem, names are local: prefix blocks, map bare names to the instance's ports.
    const std::string instance = inside_subsystem ? prefix.substr(0, prefix.size() - 1) : "";
    for (Endpoint* e : {&from, &to}) e->block = e->block.empty() ? instance : prefix + e->block;
    return {from, to};
  }

  DiagramSpec& spec_;
  ErrorList& errors_;
  size_t expanded_blocks_ = 0;
};

// A copy of `node` without source positions. A value given with --set was parsed from the
// command line, so the line/column yaml-cpp gives it (1:1) would point into the diagram file.
YAML::Node without_marks(const YAML::Node& node) {
  if (node.IsScalar()) return YAML::Node(node.Scalar());
  if (node.IsSequence()) {
    YAML::Node copy(YAML::NodeType::Sequence);
    for (const auto& item : node) copy.push_back(without_marks(item));
    return copy;
  }
  if (node.IsMap()) {
    YAML::Node copy(YAML::NodeType::Map);
    for (auto it = node.begin(); it != node.end(); ++it) copy[it->first.Scalar()] = without_marks(it->second);
    return copy;
  }
  return YAML::Node(YAML::NodeType::Null);
}

// --set block.param=value: the value replaces the block's own, as if written in the file.
void apply_block_override(DiagramSpec& spec, const std::string& key, const std::string& value) {
  const size_t dot = key.rfind('.');
  if (dot == std::string::npos) return;  // a diagram parameter, applied while reading them
  const std::string block = key.substr(0, dot);
  const std::string param = key.substr(dot + 1);
  if (spec.refused_blocks.count(block)) return;  // the block's own error is reported
  auto it = std::find_if(spec.blocks.begin(), spec.blocks.end(), [&](const BlockSpec& b) { return b.name == block; });
  if (it == spec.blocks.end()) {
    std::vector<std::string> names;
    for (const auto& b : spec.blocks) names.push_back(b.name);
    throw UserError("--set " + key + ": no block '" + block + "'" + did_you_mean(block, names));
  }
  YAML::Node copy = YAML::Clone(it->node);
  try {
    copy[param] = without_marks(YAML::Load(value));
  } catch (const YAML::Exception& e) {
    throw UserError("--set " + key + ": cannot read '" + value + "': " + e.msg);
  }
  it->node = copy;
}

// An endpoint as the user wrote it, without surrounding blanks.
std::string shown_endpoint(const std::string& raw) {
  const size_t begin = raw.find_first_not_of(" \t"), end = raw.find_last_not_of(" \t");
  return begin == std::string::npos ? "" : raw.substr(begin, end - begin + 1);
}
}  // namespace

Endpoint parse_endpoint(const std::string& raw, const SourceLocation& where, bool allow_bare) {
  static const std::regex pattern(R"(^\s*([A-Za-z_][A-Za-z0-9_/]*)(?:\.([A-Za-z_][A-Za-z0-9_]*))?(?:\[\s*(\d+)\s*(?:(:)\s*(\d+)\s*)?\])?\s*$)");
  std::smatch m;
  if (!std::regex_match(raw, m, pattern))
    throw UserError(where, "cannot read signal '" + shown_endpoint(raw) +
                               "': expected block.port, block.port[i] or block.port[i:j]");
  Endpoint e;
  e.text = raw;
  e.where = where;
  if (m[2].matched) {
    e.block = m[1];
    e.port = m[2];
  } else {
    if (!allow_bare)
      throw UserError(where, "signal '" + std::string(m[1]) + "' needs a port: write block.port");
    e.port = m[1];
  }
  // An element index: digits only (the pattern says so), but possibly more than an int holds.
  const auto index = [&](const std::string& digits) {
    constexpr size_t kMaxIndexDigits = 9;  // below INT_MAX; no port is that wide anyway
    if (digits.size() > kMaxIndexDigits)
      throw UserError(where, "element index " + digits + " in '" + shown_endpoint(raw) + "' is out of range");
    return std::stoi(digits);
  };
  if (m[3].matched) {
    e.first = index(m[3]);
    if (m[4].matched) {
      const int last = index(m[5]);
      if (last <= e.first)
        throw UserError(where, "empty element range in '" + std::string(m[1]) + (m[2].matched ? "." + std::string(m[2]) : "") +
                                   "[" + std::string(m[3]) + ":" + std::string(m[5]) + "]': [i:j] needs j > i");
      e.count = last - e.first;
    } else {
      e.count = 1;
    }
  }
  return e;
}

DiagramSpec load_diagram_text(const std::string& text, const std::string& file, const LoadOptions& options) {
  const YAML::Node root = parse_yaml_text(text, file, YamlFileKind::kDiagram);
  if (!root.IsMap()) throw UserError({file, 1, 1}, "a diagram file must be a YAML mapping");
  ErrorList errors;
  check_keys(root, kTopLevelKeys, file, "diagram", errors);
  const YAML::Node version = root["rigflow"];
  if (!version.IsDefined()) {
    errors.note(UserError({file, 1, 1}, "missing 'rigflow: 1' (the schema version) at the top of the file"));
  } else if (!version.IsScalar() || version.Scalar() != "1") {
    // A file of another version is not read further.
    errors.stop(UserError(location_of(version, file), "unsupported schema version '" +
                                                          (version.IsScalar() ? version.Scalar() : std::string("?")) +
                                                          "': this rigflow reads 'rigflow: 1'"));
  }
  DiagramSpec spec;
  spec.file = file;
  spec.name = root["name"].IsDefined() ? root["name"].Scalar() : std::filesystem::path(file).stem().string();
  spec.description = root["description"].IsDefined() ? root["description"].Scalar() : "";
  spec.scope = std::make_shared<Scope>();
  Expander expander(spec, errors);
  // The blocks may use any parameter: after a wrong one the rest is not read.
  if (!errors.attempt([&] { expander.read_parameters(root["parameters"], file, *spec.scope, options.overrides); }))
    errors.throw_if_any();
  for (const auto& [key, value] : options.overrides)
    if (key.find('.') == std::string::npos && !spec.scope->scalars().count(key))
      errors.note(UserError("--set " + key + ": the diagram has no parameter '" + key + "'" +
                            did_you_mean(key, [&] {
                              std::vector<std::string> names;
                              for (const auto& [name, known_value] : spec.scope->scalars()) names.push_back(name);
                              return names;
                            }())));
  std::vector<std::string> file_stack = {std::filesystem::path(file).lexically_normal().string()};
  expander.expand(root, file, "", spec.scope, file_stack);
  expander.read_log(root["log"], file);
  read_simulation_section(root["simulation"], file, *spec.scope, spec.simulation, errors);
  for (const auto& override_entry : options.overrides)  // (a lambda may not capture a structured binding)
    errors.attempt([&] { apply_block_override(spec, override_entry.first, override_entry.second); });
  if (!options.errors_to_build) errors.throw_if_any();
  spec.errors = errors.errors();
  return spec;
}

DiagramSpec load_diagram_file(const std::string& path, const LoadOptions& options) {
  return load_diagram_text(read_yaml_file_text(path, YamlFileKind::kDiagram, {path, 0, 0}), path, options);
}

}  // namespace rigflow
