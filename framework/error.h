// Errors a user can cause (a bad diagram, a bad flag) carry the place they come from,
// and print as `FILE:LINE:COL: error: MESSAGE` like a compiler.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rigflow {

// A place in a source file. line and column are 1-based; 0 means "unknown".
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  std::string str() const;  // "file:line:col", or "file" when the line is unknown
};

// An error in what the user wrote. Its what() is the full compiler-style message.
class UserError : public std::runtime_error {
 public:
  UserError(SourceLocation where, const std::string& message);
  explicit UserError(const std::string& message);  // no location (e.g. a command-line flag)

  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// A failure while running (solver failure, NaN in a signal). Not tied to a file position.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The closest candidate to `word` by edit distance, or "" if none is close enough.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace rigflow
