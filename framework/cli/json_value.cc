#include "framework/cli/json_value.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "framework/cli/commands.h"

namespace rigflow::cli {

namespace {

// The shortest text that reads back as the same double: 0.02, not 0.020000000000000000416.
std::string shortest_number(double value) {
  char text[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) return text;
  }
  return json_number(value);
}

}  // namespace

Json Json::object() {
  Json json;
  json.kind_ = Kind::kObject;
  return json;
}

Json Json::array(std::vector<Json> items) {
  Json json;
  json.kind_ = Kind::kArray;
  json.items_ = std::move(items);
  return json;
}

Json Json::strings(const std::vector<std::string>& items) {
  Json json = array();
  for (const auto& item : items) json.push(item);
  return json;
}

Json& Json::set(const std::string& key, Json value) {
  (*this)[key] = std::move(value);
  return *this;
}

Json& Json::push(Json value) {
  items_.push_back(std::move(value));
  return *this;
}

Json& Json::operator[](const std::string& key) {
  const auto found = std::find(keys_.begin(), keys_.end(), key);
  if (found != keys_.end()) return items_[static_cast<size_t>(found - keys_.begin())];
  keys_.push_back(key);
  items_.emplace_back();
  return items_.back();
}

bool Json::has(const std::string& key) const { return std::find(keys_.begin(), keys_.end(), key) != keys_.end(); }

std::string Json::dump() const {
  std::string out;
  write(out, 0);
  return out;
}

void Json::write(std::string& out, int indent) const {
  const std::string inner(static_cast<size_t>(indent + 2), ' ');
  switch (kind_) {
    case Kind::kNull: out += "null"; return;
    case Kind::kBool: out += bool_ ? "true" : "false"; return;
    case Kind::kNumber: out += std::isfinite(number_) ? shortest_number(number_) : "null"; return;
    case Kind::kString: out += json_string(text_); return;
    case Kind::kArray: {
      const bool inline_items = std::all_of(items_.begin(), items_.end(), [](const Json& j) { return j.is_plain(); });
      out += "[";
      for (size_t i = 0; i < items_.size(); ++i) {
        out += i ? "," : "";
        out += inline_items ? (i ? " " : "") : "\n" + inner;
        items_[i].write(out, indent + 2);
      }
      if (!inline_items && !items_.empty()) out += "\n" + std::string(static_cast<size_t>(indent), ' ');
      out += "]";
      return;
    }
    case Kind::kObject: {
      out += "{";
      for (size_t i = 0; i < items_.size(); ++i) {
        out += (i ? ",\n" : "\n") + inner + json_string(keys_[i]) + ": ";
        items_[i].write(out, indent + 2);
      }
      if (!items_.empty()) out += "\n" + std::string(static_cast<size_t>(indent), ' ');
      out += "}";
      return;
    }
  }
}

}  // namespace rigflow::cli
