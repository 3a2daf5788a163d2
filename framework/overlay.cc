#include "framework/overlay.h"

#include <algorithm>

#include "framework/loader.h"
#include "framework/values.h"
#include "framework/yaml_reader.h"

namespace rigflow {

std::vector<OverlayEntry> read_overlay_file(const std::string& path) {
  const YAML::Node root = parse_yaml_text(read_yaml_file_text(path, YamlFileKind::kDiagram, {path, 0, 0}), path,
                                          YamlFileKind::kDiagram);
  std::vector<OverlayEntry> entries;
  if (root.IsNull()) return entries;
  if (!root.IsMap()) throw UserError(SourceLocation{path, 1, 1}, "an overlay must be a mapping of block.param: value");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const SourceLocation where = location_of(it->first, path);
    if (!it->second.IsScalar() && !it->second.IsSequence())
      throw UserError(location_of(it->second, path), "overlay '" + it->first.Scalar() +
                                                         "': expected a number, an expression or a list");
    YAML::Emitter emitter;
    emitter << YAML::Flow << it->second;
    entries.push_back({it->first.Scalar(), emitter.c_str(), where});
  }
  return entries;
}

DiagramSpec load_diagram_with_overlays(const std::string& path, const std::vector<std::string>& overlays,
                                       const std::map<std::string, std::string>& sets, const BlockRegistry& registry) {
  LoadOptions options;
  if (!overlays.empty()) {
    const DiagramSpec plain = load_diagram_file(path);
    for (const auto& file : overlays)
      for (const auto& entry : read_overlay_file(file)) {
        const std::size_t dot = entry.key.rfind('.');
        if (dot == std::string::npos) {
          if (!plain.scope->scalars().count(entry.key)) {
            std::vector<std::string> names;
            for (const auto& [name, value] : plain.scope->scalars()) names.push_back(name);
            throw UserError(entry.where, "the diagram " + path + " has no parameter '" + entry.key + "'" +
                                             did_you_mean(entry.key, names));
          }
        } else {
          const std::string block = entry.key.substr(0, dot), param = entry.key.substr(dot + 1);
          const auto found = std::find_if(plain.blocks.begin(), plain.blocks.end(),
                                          [&](const BlockSpec& b) { return b.name == block; });
          if (found == plain.blocks.end()) {
            std::vector<std::string> names;
            for (const auto& b : plain.blocks) names.push_back(b.name);
            throw UserError(entry.where, "the diagram " + path + " has no block '" + block + "'" + did_you_mean(block, names));
          }
          std::vector<std::string> names;
          if (registry.contains(found->type))
            for (const auto& p : registry.doc(found->type).parameters) names.push_back(p.name);
          for (const auto& p : common_block_keys()) names.push_back(p.name);
          if (std::find(names.begin(), names.end(), param) == names.end())
            throw UserError(entry.where, "block '" + block + "' of type '" + found->type + "' has no parameter '" + param +
                                             "'" + did_you_mean(param, names));
        }
        options.overrides[entry.key] = entry.value;
      }
  }
  for (const auto& [key, value] : sets) options.overrides[key] = value;
  options.errors_to_build = true;
  return load_diagram_file(path, options);
}

}  // namespace rigflow
