// Reading numbers back out of rigflow's JSON output in tests, without a JSON library: the
// value under a key, a number or a nested list of numbers, flattened in order.
#pragma once

#include <regex>
#include <string>
#include <vector>

namespace rigflow::testing {

// The numbers of the first JSON value under `key` ({} when the key is absent).
inline std::vector<double> json_numbers(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\": ";
  const size_t at = json.find(quoted);
  if (at == std::string::npos) return {};
  size_t end = json.find_first_of(",}\n", at + quoted.size());
  if (json[at + quoted.size()] == '[') {
    int depth = 0;
    for (end = at + quoted.size(); end < json.size(); ++end) {
      if (json[end] == '[') ++depth;
      if (json[end] == ']' && --depth == 0) break;
    }
  }
  const std::string value = json.substr(at + quoted.size(), end - at - quoted.size() + 1);
  std::vector<double> out;
  static const std::regex number(R"([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
  for (auto it = std::sregex_iterator(value.begin(), value.end(), number); it != std::sregex_iterator(); ++it)
    out.push_back(std::stod(it->str()));
  return out;
}

}  // namespace rigflow::testing
