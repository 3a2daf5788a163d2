#include "framework/yaml_reader.h"

#include <algorithm>
#include <cstdio>

#include "framework/guarded_file.h"
#include "framework/values.h"

namespace rigflow {

namespace {

std::string too_large(const std::string& path, YamlFileKind kind) {
  return "'" + path + "' is larger than 16 MiB, the limit for a " + yaml_file_name(kind);
}

// The length of the UTF-8 sequence starting at s[i], or 0 when it is not valid UTF-8.
size_t utf8_length(const std::string& s, size_t i) {
  const auto byte = [&](size_t k) { return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0u; };
  const unsigned c = byte(0);
  if (c < 0x80) return 1;
  size_t n;
  unsigned low = 0x80, high = 0xbf;  // the range of the second byte
  if (c >= 0xc2 && c <= 0xdf) n = 2;
  else if (c >= 0xe0 && c <= 0xef) n = 3, low = c == 0xe0 ? 0xa0 : 0x80, high = c == 0xed ? 0x9f : 0xbf;
  else if (c >= 0xf0 && c <= 0xf4) n = 4, low = c == 0xf0 ? 0x90 : 0x80, high = c == 0xf4 ? 0x8f : 0xbf;
  else return 0;
  if (byte(1) < low || byte(1) > high) return 0;
  for (size_t k = 2; k < n; ++k)
    if ((byte(k) & 0xc0) != 0x80) return 0;
  return n;
}

// Refuses, before yaml-cpp sees the text, what it would crash, hang or exhaust memory on:
// bytes that are not UTF-8, nesting too deep for its recursive parser, too many entries.
// The nesting and entries are over-estimated (indentation levels + '-' and '?' indicators +
// brackets; lines + commas) without a full YAML grammar, far above what a file needs.
void prescan(const std::string& text, const std::string& file, YamlFileKind kind) {
  if (text.size() > kMaxYamlFileBytes) throw UserError({file, 0, 0}, too_large(file, kind));
  int line = 1, column = 1;
  std::vector<size_t> indents;  // indentation of the enclosing block levels
  size_t indent = 0, flow = 0, indicators = 0, entries = 0;
  bool line_start = true, comment = false;
  char quote = 0;
  const auto fail = [&](const std::string& message) { throw UserError({file, line, column}, message); };
  const auto count_entry = [&] {
    if (++entries > kMaxYamlEntries)
      fail("more than " + std::to_string(kMaxYamlEntries) + " entries in lists and mappings");
  };
  for (size_t i = 0; i < text.size(); ++column) {
    const char c = text[i];
    const size_t length = utf8_length(text, i);
    if (length == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(c));
      fail(std::string("invalid UTF-8 (byte ") + hex + "): " + yaml_file_name(kind) + "s must be UTF-8 text");
    }
    const char prev = i ? text[i - 1] : '\n';
    const char next = i + 1 < text.size() ? text[i + 1] : '\n';
    const bool after_space = prev == ' ' || prev == '\t' || prev == '\n' || prev == '\r';
    i += length;
    if (c == '\n') {
      ++line, column = 0, indent = 0, indicators = 0, line_start = true, comment = false;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"' && next > ' ' && next < 0x7f) ++i, ++column;  // an escaped character
      else if (c == quote) quote = 0;
      continue;
    }
    if (line_start && c == ' ') {
      ++indent;
      continue;
    }
    if (c == '#' && after_space) {
      comment = true;
      continue;
    }
    if (line_start && flow == 0 && c != '\r') {  // the first thing on a line in block context
      while (!indents.empty() && indents.back() > indent) indents.pop_back();
      if (indents.empty() || indents.back() < indent) indents.push_back(indent);
      count_entry();
    }
    line_start = false;
    if ((c == '\'' || c == '"') && (after_space || prev == '[' || prev == '{' || prev == ',')) {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++flow;
    } else if ((c == ']' || c == '}') && flow > 0) {
      --flow;
    } else if (c == ',' && flow > 0) {
      count_entry();
    } else if ((c == '-' || c == '?') && after_space && (next == ' ' || next == '\n') && flow == 0) {
      ++indicators;  // "- - x" nests one level per dash
    } else {
      continue;
    }
    if (indents.size() + indicators + flow > kMaxYamlNesting)
      fail("nesting deeper than " + std::to_string(kMaxYamlNesting) + " levels of lists and mappings");
  }
}

// Walks the parsed tree as its readers will, aliases expanded, and refuses it past the limits:
// ten lists of ten aliases to the list before are 10^10 entries in 200 bytes, and an alias
// inside its own anchor is a cycle. yaml-cpp places an alias's node where its anchor is.
class AliasBound {
 public:
  explicit AliasBound(const std::string& file) : file_(file) {}

  void walk(const YAML::Node& node, size_t depth) {
    if (!node.IsSequence() && !node.IsMap()) return;
    if (depth >= kMaxYamlNesting)
      throw UserError(location_of(node, file_), "nesting deeper than " + std::to_string(kMaxYamlNesting) +
                                                    " levels of lists and mappings (does an alias sit inside its "
                                                    "own anchor?)");
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (++entries_ > kMaxYamlEntries)
        throw UserError(location_of(node, file_), "aliases expand the file to more than " +
                                                      std::to_string(kMaxYamlEntries) +
                                                      " entries in lists and mappings");
      if (node.IsMap()) {
        walk(it->first, depth + 1);
        walk(it->second, depth + 1);
      } else {
        walk(*it, depth + 1);
      }
    }
  }

 private:
  const std::string& file_;
  size_t entries_ = 0;
};

}  // namespace

const char* yaml_file_name(YamlFileKind kind) {
  switch (kind) {
    case YamlFileKind::kRig: return "rig file";
    case YamlFileKind::kSweep: return "sweep file";
    case YamlFileKind::kDiagram: break;
  }
  return "diagram file";
}

std::string read_yaml_file_text(const std::string& path, YamlFileKind kind, const SourceLocation& referenced_from) {
  return read_guarded_file_text(path, yaml_file_name(kind), kMaxYamlFileBytes, referenced_from);
}

YAML::Node parse_yaml_text(const std::string& text, const std::string& file, YamlFileKind kind) {
  prescan(text, file, kind);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp's wording for an unclosed bracket is cryptic; say what to look for.
    std::string hint;
    if (e.msg.find("end of map flow not found") != std::string::npos) hint = " (a '{' is not closed by '}')";
    if (e.msg.find("end of sequence flow not found") != std::string::npos) hint = " (a '[' is not closed by ']')";
    throw UserError({file, e.mark.line + 1, e.mark.column + 1}, "invalid YAML: " + e.msg + hint);
  }
  if (kind != YamlFileKind::kDiagram) AliasBound(file).walk(root, 0);
  return root;
}

YAML::Node read_yaml_file(const std::string& path, YamlFileKind kind) {
  return parse_yaml_text(read_yaml_file_text(path, kind, {path, 0, 0}), path, kind);
}

void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& file,
                const std::string& what, ErrorList& errors) {
  if (!map.IsMap()) {
    errors.note(UserError(location_of(map, file), what + " must be a mapping"));
    return;
  }
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) {
      errors.note(UserError(location_of(it->first, file), "a key in " + what + " must be a name, not a list or mapping"));
      continue;
    }
    const std::string key = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    // Without a close match, list the keys that are allowed here.
    std::string hint = did_you_mean(key, allowed);
    if (hint.empty()) {
      hint = " (expected one of: ";
      for (size_t i = 0; i < allowed.size(); ++i) hint += (i ? ", " : "") + allowed[i];
      hint += ")";
    }
    errors.note(UserError(location_of(it->first, file), "unknown key '" + key + "' in " + what + hint));
  }
}

void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& file,
                const std::string& what) {
  ErrorList errors;
  check_keys(map, allowed, file, what, errors);
  errors.throw_if_any();
}

}  // namespace rigflow
