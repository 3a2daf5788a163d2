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
  // Several independent errors found in one pass, reported together like a compiler's: what()
  // has one line per error (up to kMaxErrorsReported, then how many more); where() and
  // message() are the first one's. `errors` must not be empty.
  explicit UserError(const std::vector<UserError>& errors);

  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// A command line that is wrong (a missing option that only the command can tell is needed):
// `rigflow` exits 2 for it, as for what CLI11 refuses, rather than 1 for a bad file.
class UsageError : public UserError {
 public:
  explicit UsageError(const std::string& message) : UserError(message) {}
};

inline constexpr int kMaxErrorsReported = 20;

// Thrown when an ErrorList is full: the errors so far, reported at once. Looking further would
// report nothing more, and a reader collecting errors at several levels must let it through.
class TooManyErrors : public UserError {
 public:
  explicit TooManyErrors(const std::vector<UserError>& errors) : UserError(errors) {}
};

// Collects the independent errors of one pass (a diagram's blocks, its wires) so that they are
// reported at once, up to kMaxErrorsReported.
class ErrorList {
 public:
  // Holds `error`; throws TooManyErrors once kMaxErrorsReported are held (stop looking).
  void note(const UserError& error) {
    errors_.push_back(error);
    if (static_cast<int>(errors_.size()) >= kMaxErrorsReported) throw TooManyErrors(errors_);
  }
  // Holds `error` and throws every error held: a mistake after which nothing more is read.
  [[noreturn]] void stop(const UserError& error) {
    errors_.push_back(error);
    throw TooManyErrors(errors_);
  }
  // Runs `read`; a UserError it throws is noted. False when it threw.
  template <class Read>
  bool attempt(Read&& read) {
    try {
      read();
      return true;
    } catch (const TooManyErrors&) {
      throw;
    } catch (const UserError& e) {
      note(e);
      return false;
    }
  }
  bool empty() const { return errors_.empty(); }
  const std::vector<UserError>& errors() const { return errors_; }
  // Throws every error held as one UserError, if there is any.
  void throw_if_any() const {
    if (!errors_.empty()) throw errors_.size() == 1 ? errors_.front() : UserError(errors_);
  }

 private:
  std::vector<UserError> errors_;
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
