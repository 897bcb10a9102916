// Typed, range-checked reads out of a located JSON document: every failure is an InputError
// with the file, line, column and field ("route[3].angle_deg") of the offending value.
#pragma once

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>

#include "network/json_doc.h"
#include "network/network.h"

namespace pipeclimb::network {
namespace reader_detail {
using json = nlohmann::json;

inline std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

inline std::string Display(const std::string& ptr) { return FieldName(ptr); }

inline std::string Shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

inline std::string TypeName(const json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  if (v.is_boolean()) return "a boolean";
  return "null";
}

}  // namespace reader_detail

// Reads typed values out of the document, failing with the value's location.
class JsonReader {
 public:
  explicit JsonReader(const JsonDoc& doc) : doc_(doc) {}

  [[noreturn]] void Fail(const std::string& ptr, const std::string& msg) const {
    throw InputError(doc_.file(), doc_.LocOf(ptr), reader_detail::Display(ptr), msg);
  }
  SourceLoc Loc(const std::string& ptr) const { return doc_.LocOf(ptr); }

  const nlohmann::json& At(const std::string& ptr) const { return doc_.root().at(nlohmann::json::json_pointer(ptr)); }
  bool Has(const std::string& obj, const std::string& key) const {
    if (!obj.empty() && !doc_.root().contains(nlohmann::json::json_pointer(obj))) return false;
    const nlohmann::json& o = obj.empty() ? doc_.root() : At(obj);
    return o.is_object() && o.contains(key);
  }

  const nlohmann::json& Object(const std::string& ptr, const std::string& what) const {
    const nlohmann::json& v = ptr.empty() ? doc_.root() : At(ptr);
    if (!v.is_object()) Fail(ptr, reader_detail::Shown(v) + " is " + reader_detail::TypeName(v) + "; expected " + what);
    return v;
  }

  void AllowOnly(const std::string& obj, std::initializer_list<std::string_view> allowed,
                 const std::string& what) const {
    const nlohmann::json& o = obj.empty() ? doc_.root() : At(obj);
    for (auto it = o.begin(); it != o.end(); ++it) {
      bool ok = false;
      for (auto a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        Fail(obj + "/" + it.key(), "unknown field \"" + it.key() + "\" for " + what +
                                       " (allowed: " + list + ")");
      }
    }
  }

  void Require(const std::string& obj, const std::string& key, const std::string& what) const {
    if (!Has(obj, key)) Fail(obj, "missing field \"" + key + "\" (required for " + what + ")");
  }

  double Number(const std::string& ptr) const {
    const nlohmann::json& v = At(ptr);
    if (!v.is_number()) Fail(ptr, reader_detail::Shown(v) + " is " + reader_detail::TypeName(v) + "; expected a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) Fail(ptr, reader_detail::Shown(v) + " is not a finite number");
    return d;
  }

  /// A length in mm within [min, max] (the default lower bound is a physically meaningful 0.01 mm).
  double Length(const std::string& ptr, double max = kMaxLengthMm, double min = kMinLengthMm) const {
    double d = Number(ptr);
    if (!(d >= min) || d > max)
      Fail(ptr, reader_detail::Fmt(d) + " is outside the allowed range [" + reader_detail::Fmt(min) + ", " +
                    reader_detail::Fmt(max) + "] mm");
    return d;
  }

  std::string String(const std::string& ptr) const {
    const nlohmann::json& v = At(ptr);
    if (!v.is_string()) Fail(ptr, reader_detail::Shown(v) + " is " + reader_detail::TypeName(v) + "; expected a string");
    return v.get<std::string>();
  }

  std::string Enum(const std::string& ptr, std::initializer_list<std::string_view> allowed) const {
    std::string s = String(ptr);
    std::string list;
    for (auto a : allowed) {
      if (s == a) return s;
      list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
    }
    Fail(ptr, "\"" + s + "\" is not allowed (allowed: " + list + ")");
  }

  // A direction: [x, y, z] (any non-zero length) or "+x" ... "-z". Returned unit length.
  Vec3 Direction(const std::string& ptr) const {
    const nlohmann::json& v = At(ptr);
    if (v.is_string()) {
      static const std::pair<const char*, Vec3> kNamed[] = {
          {"+x", Vec3::UnitX()}, {"-x", -Vec3::UnitX()}, {"+y", Vec3::UnitY()},
          {"-y", -Vec3::UnitY()}, {"+z", Vec3::UnitZ()}, {"-z", -Vec3::UnitZ()}};
      for (const auto& [name, dir] : kNamed)
        if (v.get<std::string>() == name) return dir;
      Fail(ptr, reader_detail::Shown(v) + " is not a direction (allowed: [x, y, z] or \"+x\", \"-x\", \"+y\", "
                           "\"-y\", \"+z\", \"-z\")");
    }
    return Vec3Of(ptr, /*allow_zero=*/false);  // as written: messages show the user's numbers
  }

  Vec3 Vec3Of(const std::string& ptr, bool allow_zero) const {
    const nlohmann::json& v = At(ptr);
    if (!v.is_array() || v.size() != 3)
      Fail(ptr, reader_detail::Shown(v) + " is " + (v.is_array() ? "an array of " + std::to_string(v.size()) +
                                                        " values"
                                                  : reader_detail::TypeName(v)) +
                    "; expected [x, y, z]");
    Vec3 out;
    for (int k = 0; k < 3; ++k) {
      out[k] = Number(ptr + "/" + std::to_string(k));
      if (std::abs(out[k]) > kMaxCoordinateMm)
        Fail(ptr + "/" + std::to_string(k),
             reader_detail::Fmt(out[k]) + " is outside the allowed range [-1e8, 1e8]");
    }
    if (!allow_zero && out.norm() < 1e-12)
      Fail(ptr, "[" + reader_detail::Fmt(out.x()) + ", " + reader_detail::Fmt(out.y()) + ", " + reader_detail::Fmt(out.z()) +
                    "] is a zero vector (allowed: a direction [x, y, z] of non-zero length, or "
                    "\"+x\", \"-x\", \"+y\", \"-y\", \"+z\", \"-z\")");
    return out;
  }

  const std::string& file() const { return doc_.file(); }

 private:
  const JsonDoc& doc_;
};


}  // namespace pipeclimb::network
