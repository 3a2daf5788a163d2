// The one guarded reader of every YAML file rigflow reads: diagrams (and their subsystem
// files), rig files and sweep files. Before yaml-cpp sees a file it refuses directories,
// devices and pipes, files over 16 MiB, bytes that are not UTF-8, nesting deeper than 200
// levels and more than 100000 list and mapping entries; after parsing, rig and sweep files
// are also held to 100000 entries with their aliases expanded. Every refusal is a placed
// UserError (FILE:LINE:COL: error: ...), never a crash, a hang or unbounded memory.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>
#include <vector>

#include "framework/error.h"

namespace rigflow {

// What a file is, for messages ("'x' is a directory, not a rig file") and for which guards apply.
enum class YamlFileKind { kDiagram, kRig, kSweep };

// "diagram file", "rig file", "sweep file".
const char* yaml_file_name(YamlFileKind kind);

inline constexpr std::size_t kMaxYamlFileBytes = 16 << 20;  // 16 MiB
inline constexpr std::size_t kMaxYamlNesting = 200;         // levels of lists and mappings
inline constexpr std::size_t kMaxYamlEntries = 100000;      // entries of lists and mappings in one file

// The text of the file at `path`. Errors are placed at `referenced_from`: the file itself when it
// was named on the command line ({path, 0, 0}), or the key that names it in another file.
std::string read_yaml_file_text(const std::string& path, YamlFileKind kind, const SourceLocation& referenced_from);

// Parses `text` (named `file` in messages) under the guards above. YAML syntax errors are placed too.
// A diagram's aliases are bounded where the loader expands them (blocks, subsystems, number lists),
// which places the error at the use; a rig or sweep file's are bounded here, over the whole tree.
YAML::Node parse_yaml_text(const std::string& text, const std::string& file, YamlFileKind kind);

// read_yaml_file_text, then parse_yaml_text; the file names itself in messages.
YAML::Node read_yaml_file(const std::string& path, YamlFileKind kind);

// Refuses a node that is not a mapping ("WHAT must be a mapping"), a key that is not a name, and
// a key not in `allowed`: "unknown key 'tpye' in WHAT (did you mean 'type'?)", or, without a
// close match, the list of the keys allowed there. Every error is placed at the culprit.
void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& file,
                const std::string& what);
// The same, adding every unknown key to `errors` rather than throwing at the first.
void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& file,
                const std::string& what, ErrorList& errors);

}  // namespace rigflow
