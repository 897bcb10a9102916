#include "core/errors.h"

namespace pipeclimb {
namespace {
std::string Format(const std::string& file, SourceLoc loc, const std::string& field,
                   const std::string& message) {
  std::string s = file;
  if (loc.line > 0) s += ":" + std::to_string(loc.line) + ":" + std::to_string(loc.column);
  s += ": ";
  if (!field.empty()) s += field + ": ";
  return s + message;
}
}  // namespace

InputError::InputError(std::string file, SourceLoc loc, std::string field, std::string message)
    : std::runtime_error(Format(file, loc, field, message)),
      file_(std::move(file)),
      loc_(loc),
      field_(std::move(field)),
      message_(std::move(message)) {}

void FailInvariant(const char* condition, const char* file, int line, const std::string& message) {
  throw InternalError(std::string("invariant (") + condition + ") failed at " + file + ":" +
                      std::to_string(line) + ": " + message);
}

std::string Warning::ToString() const { return Format(file, loc, field, message); }

}  // namespace pipeclimb
