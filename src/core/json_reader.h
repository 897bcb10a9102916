// Typed, range-checked reads out of a located JSON document: every failure is an InputError with
// the file, line, column and field ("route[3].angle_deg") of the offending value, the value, and
// what is allowed. The network and robot readers sit on it.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <string>
#include <string_view>

#include "core/json_doc.h"

namespace pipeclimb {

class JsonReader {
 public:
  explicit JsonReader(const JsonDoc& doc) : doc_(doc) {}

  [[noreturn]] void Fail(const std::string& ptr, const std::string& msg) const;
  SourceLoc Loc(const std::string& ptr) const { return doc_.LocOf(ptr); }
  const std::string& file() const { return doc_.file(); }

  const nlohmann::json& At(const std::string& ptr) const;
  /// Does the object at `obj` ("" = the root) have `key`?
  bool Has(const std::string& obj, const std::string& key) const;
  const nlohmann::json& Object(const std::string& ptr, const std::string& what) const;
  /// Fails on the first key of the object at `obj` that is not in `allowed`.
  void AllowOnly(const std::string& obj, std::initializer_list<std::string_view> allowed,
                 const std::string& what) const;
  void Require(const std::string& obj, const std::string& key, const std::string& what) const;

  /// A finite number.
  double Number(const std::string& ptr) const;
  /// A number in [min, max], shown with `unit` in the message.
  double InRange(const std::string& ptr, double min, double max, const std::string& unit) const;
  std::string String(const std::string& ptr) const;
  std::string Enum(const std::string& ptr, std::initializer_list<std::string_view> allowed) const;
  /// A direction: [x, y, z] (any non-zero length, each co-ordinate within ±`max_abs`) or one of
  /// "+x" ... "-z"; returned as written (not normalised).
  Eigen::Vector3d Direction(const std::string& ptr, double max_abs) const;
  /// [x, y, z], each within ±`max_abs`; a zero vector only when `allow_zero`.
  Eigen::Vector3d Vector(const std::string& ptr, bool allow_zero, double max_abs) const;

  /// A value for a message: its JSON text, shortened.
  static std::string Shown(const nlohmann::json& v);
  /// "a number", "a string", ...
  static std::string TypeName(const nlohmann::json& v);

 private:
  const JsonDoc& doc_;
};

}  // namespace pipeclimb
