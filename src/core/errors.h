// Typed errors for caller input and for outputs, shared by every layer. Library layers throw these;
// src/cli prints them and maps them to exit codes (2 for InputError, 3 for OutputError).
#pragma once

#include <stdexcept>
#include <string>

namespace pipeclimb {

/// A 1-based line and column in a text file; line 0 means "no position" (e.g. a missing file).
struct SourceLoc {
  int line = 0;
  int column = 0;
};

/// Invalid user input: names the file, the position, the field (`route[3].angle_deg`), the value
/// and what is allowed. what() is "file:line:col: field: message".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, SourceLoc loc, std::string field, std::string message);

  const std::string& file() const { return file_; }
  SourceLoc loc() const { return loc_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  SourceLoc loc_;
  std::string field_;
  std::string message_;
};

/// An output that could not be written (a full disk, a missing folder): exit 3.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A broken invariant of our own: a bug, never the user's input (exit 3, "internal error").
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Throws InternalError naming the condition, the source place and `message`.
[[noreturn]] void FailInvariant(const char* condition, const char* file, int line,
                                const std::string& message);

/// A warning about the input that does not stop the run (same location fields as InputError).
struct Warning {
  std::string file;
  SourceLoc loc;
  std::string field;
  std::string message;
  std::string ToString() const;
};

}  // namespace pipeclimb

/// PC_DEMAND(cond, message): our own invariant (a bug when it fails), distinct from caller input,
/// which throws InputError (as Drake's DRAKE_DEMAND is distinct from DRAKE_THROW_UNLESS).
#define PC_DEMAND(condition, message)                                                        \
  do {                                                                                       \
    if (!(condition)) ::pipeclimb::FailInvariant(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
