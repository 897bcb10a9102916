// A JSON document that remembers where every value is in its file (the strict reading every
// input format of pipeclimb's own goes through).
//
// nlohmann::json parses; a SAX handler fed through a counting input iterator records the byte
// offset of every value, so validation errors can name line and column. Duplicate object keys
// are rejected (nlohmann would silently keep the last one).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <unordered_map>

#include "core/errors.h"

namespace pipeclimb {

class JsonDoc {
 public:
  /// Parses `text` (named `file` in messages). Throws InputError on a syntax error or a duplicate
  /// key.
  static JsonDoc Parse(const std::string& text, const std::string& file);
  /// Reads (files::ReadInputFile: a regular file of at most `max_bytes`) and parses a file.
  static JsonDoc Load(const std::string& path, std::string_view what, std::size_t max_bytes);

  const nlohmann::json& root() const { return root_; }
  const std::string& file() const { return file_; }
  /// Position of the value at a JSON pointer ("/route/3/angle_deg"), or of its nearest ancestor.
  SourceLoc LocOf(const std::string& pointer) const;

 private:
  nlohmann::json root_;
  std::string file_;
  std::unordered_map<std::string, SourceLoc> locs_;
};

/// A JSON pointer as a field name for messages: "/route/3/angle_deg" -> "route[3].angle_deg".
std::string FieldName(const std::string& pointer);

/// Deepest nesting of arrays and objects accepted (network files need 4).
inline constexpr int kMaxJsonDepth = 64;

}  // namespace pipeclimb
