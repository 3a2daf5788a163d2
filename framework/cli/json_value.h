// A small JSON document builder for `rigflow schema`: objects keep the order their keys were
// set in, so the printed schema is stable and can be kept in the repository and compared.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

namespace rigflow::cli {

class Json {
 public:
  Json() = default;  // null
  Json(bool value) : kind_(Kind::kBool), bool_(value) {}         // NOLINT: implicit by design
  Json(int value) : kind_(Kind::kNumber), number_(value) {}      // NOLINT
  Json(double value) : kind_(Kind::kNumber), number_(value) {}   // NOLINT
  Json(const char* text) : kind_(Kind::kString), text_(text) {}  // NOLINT
  Json(std::string text) : kind_(Kind::kString), text_(std::move(text)) {}  // NOLINT

  static Json object();
  static Json array(std::vector<Json> items = {});
  // An array of strings: Json::strings({"number", "string"}).
  static Json strings(const std::vector<std::string>& items);

  // Object: sets `key` (replacing an earlier value, keeping its place). Returns *this.
  Json& set(const std::string& key, Json value);
  // Array: appends. Returns *this.
  Json& push(Json value);
  // Object: the value of `key`, added as null if absent.
  Json& operator[](const std::string& key);
  bool has(const std::string& key) const;
  bool is_array() const { return kind_ == Kind::kArray; }

  // Indented by two spaces; arrays of plain values stay on one line.
  std::string dump() const;

 private:
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  void write(std::string& out, int indent) const;
  bool is_plain() const { return kind_ != Kind::kArray && kind_ != Kind::kObject; }

  Kind kind_ = Kind::kNull;
  bool bool_ = false;
  double number_ = 0;
  std::string text_;
  std::vector<Json> items_;       // array items, or object values
  std::vector<std::string> keys_;  // object keys, parallel to items_
};

}  // namespace rigflow::cli
