#include "core/json_reader.h"

#include <cmath>

#include "core/format.h"

namespace pipeclimb {
namespace {
using json = nlohmann::json;
std::string Num(double v) { return format::Sig(v, 10); }
// A bound such as 1e8 as "1e8" (as the README writes it), other values with Num.
std::string Bound(double v) {
  const double e = std::round(std::log10(v));
  return v >= 1e6 && std::pow(10.0, e) == v ? "1e" + std::to_string(static_cast<int>(e)) : Num(v);
}
}  // namespace

std::string JsonReader::Shown(const json& v) {
  std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string JsonReader::TypeName(const json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  if (v.is_boolean()) return "a boolean";
  return "null";
}

void JsonReader::Fail(const std::string& ptr, const std::string& msg) const {
  throw InputError(doc_.file(), doc_.LocOf(ptr), FieldName(ptr), msg);
}

const json& JsonReader::At(const std::string& ptr) const {
  return ptr.empty() ? doc_.root() : doc_.root().at(json::json_pointer(ptr));
}

bool JsonReader::Has(const std::string& obj, const std::string& key) const {
  if (!obj.empty() && !doc_.root().contains(json::json_pointer(obj))) return false;
  const json& o = At(obj);
  return o.is_object() && o.contains(key);
}

const json& JsonReader::Object(const std::string& ptr, const std::string& what) const {
  const json& v = At(ptr);
  if (!v.is_object()) Fail(ptr, Shown(v) + " is " + TypeName(v) + "; expected " + what);
  return v;
}

void JsonReader::AllowOnly(const std::string& obj, std::initializer_list<std::string_view> allowed,
                           const std::string& what) const {
  const json& o = At(obj);
  for (auto it = o.begin(); it != o.end(); ++it) {
    bool ok = false;
    for (auto a : allowed) ok = ok || it.key() == a;
    if (ok) continue;
    std::string list;
    for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    Fail(obj + "/" + it.key(),
         "unknown field \"" + it.key() + "\" for " + what + " (allowed: " + list + ")");
  }
}

void JsonReader::Require(const std::string& obj, const std::string& key,
                         const std::string& what) const {
  if (!Has(obj, key)) Fail(obj, "missing field \"" + key + "\" (required for " + what + ")");
}

double JsonReader::Number(const std::string& ptr) const {
  const json& v = At(ptr);
  if (!v.is_number()) Fail(ptr, Shown(v) + " is " + TypeName(v) + "; expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) Fail(ptr, Shown(v) + " is not a finite number");
  return d;
}

double JsonReader::InRange(const std::string& ptr, double min, double max,
                           const std::string& unit) const {
  const double d = Number(ptr);
  if (!(d >= min) || d > max)
    Fail(ptr, Num(d) + " is outside the allowed range [" + Num(min) + ", " + Num(max) + "]" +
                  (unit.empty() ? "" : " " + unit));
  return d;
}

std::string JsonReader::String(const std::string& ptr) const {
  const json& v = At(ptr);
  if (!v.is_string()) Fail(ptr, Shown(v) + " is " + TypeName(v) + "; expected a string");
  return v.get<std::string>();
}

std::string JsonReader::Enum(const std::string& ptr,
                             std::initializer_list<std::string_view> allowed) const {
  const std::string s = String(ptr);
  std::string list;
  for (auto a : allowed) {
    if (s == a) return s;
    list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
  }
  Fail(ptr, "\"" + s + "\" is not allowed (allowed: " + list + ")");
}

Eigen::Vector3d JsonReader::Direction(const std::string& ptr, double max_abs) const {
  const json& v = At(ptr);
  if (v.is_string()) {
    static const std::pair<const char*, Eigen::Vector3d> kNamed[] = {
        {"+x", Eigen::Vector3d::UnitX()}, {"-x", -Eigen::Vector3d::UnitX()},
        {"+y", Eigen::Vector3d::UnitY()}, {"-y", -Eigen::Vector3d::UnitY()},
        {"+z", Eigen::Vector3d::UnitZ()}, {"-z", -Eigen::Vector3d::UnitZ()}};
    for (const auto& [name, dir] : kNamed)
      if (v.get<std::string>() == name) return dir;
    Fail(ptr, Shown(v) +
                  " is not a direction (allowed: [x, y, z] or \"+x\", \"-x\", \"+y\", "
                  "\"-y\", \"+z\", \"-z\")");
  }
  return Vector(ptr, /*allow_zero=*/false,
                max_abs);  // as written: messages show the user's numbers
}

Eigen::Vector3d JsonReader::Vector(const std::string& ptr, bool allow_zero, double max_abs) const {
  const json& v = At(ptr);
  if (!v.is_array() || v.size() != 3)
    Fail(ptr,
         Shown(v) + " is " +
             (v.is_array() ? "an array of " + std::to_string(v.size()) + " values" : TypeName(v)) +
             "; expected [x, y, z]");
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    out[k] = Number(ptr + "/" + std::to_string(k));
    if (std::abs(out[k]) > max_abs)
      Fail(ptr + "/" + std::to_string(k), Num(out[k]) + " is outside the allowed range [-" +
                                              Bound(max_abs) + ", " + Bound(max_abs) + "]");
  }
  if (!allow_zero && out.norm() < 1e-12)
    Fail(ptr, "[" + Num(out.x()) + ", " + Num(out.y()) + ", " + Num(out.z()) +
                  "] is a zero vector (allowed: a direction [x, y, z] of non-zero length, or "
                  "\"+x\", \"-x\", \"+y\", \"-y\", \"+z\", \"-z\")");
  return out;
}

}  // namespace pipeclimb
