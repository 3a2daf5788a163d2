#include "framework/error.h"

#include <algorithm>

namespace rigflow {

std::string SourceLocation::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

static std::string format_error(const SourceLocation& where, const std::string& message) {
  std::string place = where.str();
  return place.empty() ? "error: " + message : place + ": error: " + message;
}

UserError::UserError(SourceLocation where, const std::string& message)
    : std::runtime_error(format_error(where, message)), where_(std::move(where)), message_(message) {}

UserError::UserError(const std::string& message)
    : std::runtime_error("error: " + message), message_(message) {}

static std::string joined(const std::vector<UserError>& errors) {
  std::string text;
  const size_t shown = std::min<size_t>(errors.size(), kMaxErrorsReported);
  for (size_t i = 0; i < shown; ++i) text += (i ? "\n" : "") + std::string(errors[i].what());
  if (errors.size() > shown) text += "\nerror: " + std::to_string(errors.size() - shown) + " more errors not shown";
  return text;
}

UserError::UserError(const std::vector<UserError>& errors)
    : std::runtime_error(joined(errors)), where_(errors.front().where()), message_(errors.front().message()) {}

static size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t above = row[j];
      size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, word.size() / 3) + 1;  // allow about a third wrong
  for (const auto& candidate : candidates) {
    size_t d = edit_distance(word, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best = closest_match(word, candidates);
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

}  // namespace rigflow
