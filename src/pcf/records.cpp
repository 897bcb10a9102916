// PCF records: component keywords and their roles, attributes (END-POINT, CENTRE-POINT, ANGLE,
// BEND-RADIUS, R2_OUTER_DIAM, FLAT-DIRECTION, ...), and what each kind of component needs.
#include <charconv>
#include <cmath>
#include <map>

#include "core/limits.h"
#include "network/network.h"
#include "pcf/detail.h"

namespace pipeclimb::pcf::detail {
namespace {

using network::kMaxDiameterMm;
constexpr double kMaxCoordinateMm = limits::kMaxCoordinateMm;

std::optional<Role> RoleOf(const std::string& kw) {
  static const std::map<std::string, Role> kRoles = {{"PIPE", Role::kStraight},
                                                     {"PIPE-FIXED", Role::kStraight},
                                                     {"FLANGE", Role::kStraight},
                                                     {"VALVE", Role::kStraight},
                                                     {"WELD", Role::kStraight},
                                                     {"GASKET", Role::kStraight},
                                                     {"FILTER", Role::kStraight},
                                                     {"INSTRUMENT", Role::kStraight},
                                                     {"INSTRUMENT-DIAL", Role::kStraight},
                                                     {"MISC-COMPONENT", Role::kStraight},
                                                     {"COUPLING", Role::kStraight},
                                                     {"UNION", Role::kStraight},
                                                     {"LAP-JOINT-STUB-END", Role::kStraight},
                                                     {"LAP-JOINT-RING", Role::kStraight},
                                                     {"FLANGE-REDUCING-CONCENTRIC", Role::kReducer},
                                                     {"FLANGE-REDUCING-ECCENTRIC", Role::kReducer},
                                                     {"TRAP", Role::kStraight},
                                                     {"SPECTACLE-BLIND", Role::kStraight},
                                                     {"ELBOW", Role::kCorner},
                                                     {"BEND", Role::kCorner},
                                                     {"VALVE-ANGLE", Role::kCorner},
                                                     {"INSTRUMENT-ANGLE", Role::kCorner},
                                                     {"TEE", Role::kJunction},
                                                     {"TEE-SET-ON", Role::kJunction},
                                                     {"TEE-STUB", Role::kJunction},
                                                     {"CROSS", Role::kJunction},
                                                     {"Y-PIECE-FITTING", Role::kJunction},
                                                     {"BEND-TEED", Role::kJunction},
                                                     {"ELBOW-TEED", Role::kJunction},
                                                     {"VALVE-3WAY", Role::kJunction},
                                                     {"OLET", Role::kOlet},
                                                     {"REDUCER-CONCENTRIC", Role::kReducer},
                                                     {"REDUCER-ECCENTRIC", Role::kReducer},
                                                     {"CAP", Role::kCap},
                                                     {"FLANGE-BLIND", Role::kBlind}};
  auto it = kRoles.find(kw);
  if (it == kRoles.end()) return std::nullopt;
  return it->second;
}

bool IgnoredRecord(const std::string& kw) {
  static const char* kPrefixes[] = {
      "SUPPORT",      "END-POSITION-",      "END-CONNECTION-",  "MESSAGE-",  "ISOGEN-FILES",
      "UNITS-",       "PIPELINE-REFERENCE", "MATERIAL",         "ITEM-CODE", "TEXT",
      "FLOOR-SYMBOL", "INSULATION-SYMBOL",  "SPOOL-IDENTIFIER", "WELD-"};
  for (const char* p : kPrefixes)
    if (kw.rfind(p, 0) == 0) return true;
  return false;
}

class Parser {
 public:
  Parser(const std::string& file, std::vector<Line> lines)
      : file_(file), lines_(std::move(lines)) {}

  Parsed Run() {
    Parsed out;
    out.first_col.assign(lines_.empty() ? 1 : lines_.back().no + 1, 1);
    for (const Line& l : lines_) out.first_col[l.no] = l.toks.front().col;
    bool have_bore_units = false, have_coord_units = false, in_materials = false;
    std::map<std::string, int> unknown_kw;  // keyword -> first line
    for (size_t i = 0; i < lines_.size(); ++i) {
      const Line& l = lines_[i];
      if (l.indented) continue;  // attributes are read with their record
      size_t j = i + 1;
      while (j < lines_.size() && lines_[j].indented) ++j;
      const std::string kw = Upper(l.toks[0].s);
      if (in_materials) continue;
      if (kw == "MATERIALS") {
        in_materials = true;
        continue;
      }
      if (kw == "UNITS-CO-ORDS" || kw == "UNITS-BORE") {
        if (l.toks.size() < 2) Fail(l, 0, kw, "missing the unit (allowed: MM, INCH)");
        std::string u = Upper(l.toks[1].s);
        if (u != "MM" && u != "INCH" && u != "INCHES")
          Fail(l, 1, kw,
               "\"" + l.toks[1].s + "\" is not a unit pipeclimb reads (allowed: MM, INCH)");
        if (kw == "UNITS-CO-ORDS") {
          out.coord_scale = u == "MM" ? 1.0 : 25.4;
          have_coord_units = true;
        } else {
          out.bore_inch = u != "MM";
          have_bore_units = true;
        }
        continue;
      }
      if (kw == "PIPELINE-REFERENCE") {
        std::string name;
        for (size_t k = 1; k < l.toks.size(); ++k) name += (k > 1 ? " " : "") + l.toks[k].s;
        out.pipelines.push_back({name.empty() ? "(unnamed)" : name, l.no});
        continue;
      }
      auto role = RoleOf(kw);
      if (!role) {
        if (IgnoredRecord(kw)) continue;
        bool has_geometry = false;
        for (size_t k = i + 1; k < j; ++k) {
          std::string a = Upper(lines_[k].toks[0].s);
          has_geometry = has_geometry || a == "END-POINT" || a == "CENTRE-POINT";
        }
        if (!has_geometry) continue;  // e.g. a material or drawing record
        bool centre = false;
        int ends = 0;
        for (size_t k = i + 1; k < j; ++k) {
          std::string a = Upper(lines_[k].toks[0].s);
          centre = centre || a == "CENTRE-POINT";
          ends += a == "END-POINT";
        }
        role = centre ? (ends >= 3 ? Role::kJunction : Role::kCorner) : Role::kStraight;
        if (!unknown_kw.count(kw)) {
          unknown_kw[kw] = l.no;
          out.warnings.push_back(
              {file_,
               {l.no, 1},
               kw,
               "is not a component type pipeclimb knows; read as " +
                   std::string(*role == Role::kStraight ? "a straight piece of its bore"
                                                        : "a fitting through its CENTRE-POINT") +
                   " (first of its kind at this line)"});
        }
      }
      Component c = ReadComponent(kw, *role, i, j, out);
      c.pipeline = static_cast<int>(out.pipelines.size()) - 1;
      out.comps.push_back(std::move(c));
    }
    if (!have_coord_units)
      out.warnings.push_back({file_, {}, "UNITS-CO-ORDS", "missing; co-ordinates read as MM"});
    if (!have_bore_units)
      out.warnings.push_back({file_, {}, "UNITS-BORE", "missing; bores read as MM"});
    return out;
  }

 private:
  [[noreturn]] void Fail(const Line& l, size_t tok, const std::string& field,
                         const std::string& msg) const {
    int col =
        tok < l.toks.size()
            ? l.toks[tok].col
            : (l.toks.empty() ? 1
                              : l.toks.back().col + static_cast<int>(l.toks.back().s.size()) + 1);
    throw InputError(file_, {l.no, col}, field, msg);
  }

  double Number(const Line& l, size_t tok, const std::string& field,
                const std::string& what) const {
    if (tok >= l.toks.size())
      Fail(l, tok, field,
           "missing " + what + " (the line ends after " + std::to_string(l.toks.size() - 1) +
               " value(s))");
    std::string s = l.toks[tok].s;
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (b != e && *b == '+') ++b;
    double v = 0;
    auto [ptr, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || ptr != e || !std::isfinite(v))
      Fail(l, tok, field, "\"" + s + "\" is not a number (" + what + ")");
    return v;
  }

  bool IsNumber(const Line& l, size_t tok) const {
    if (tok >= l.toks.size()) return false;
    const std::string& s = l.toks[tok].s;
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (b != e && *b == '+') ++b;
    double v;
    auto [ptr, ec] = std::from_chars(b, e, v);
    return ec == std::errc() && ptr == e && std::isfinite(v);
  }

  Vec3 Point(const Line& l, const std::string& field, double scale) const {
    Vec3 p;
    static const char* kAxis[] = {"x (East)", "y (North)", "z (Up)"};
    for (int k = 0; k < 3; ++k) {
      p[k] = Number(l, 1 + k, field, std::string("co-ordinate ") + kAxis[k]) * scale;
      if (std::abs(p[k]) > kMaxCoordinateMm)
        Fail(l, 1 + k, field, Num(p[k], 1) + " mm is outside the allowed range [-1e8, 1e8] mm");
    }
    return p;
  }

  Component ReadComponent(const std::string& kw, Role role, size_t i, size_t j, Parsed& out) {
    const Line& head = lines_[i];
    Component c;
    c.keyword = kw;
    c.line = head.no;
    c.role = role;
    const double sc = out.coord_scale;
    std::vector<Port> branches;
    for (size_t k = i + 1; k < j; ++k) {
      const Line& l = lines_[k];
      const std::string a = Upper(l.toks[0].s);
      if (a == "END-POINT" || a == "BRANCH1-POINT" || a == "BRANCH2-POINT" ||
          a == "BRANCH3-POINT") {
        Port pt;
        pt.p = Point(l, a, sc);
        pt.line = l.no;
        if (IsNumber(l, 4)) {
          pt.bore = Number(l, 4, a, "bore");
          const double bore_mm = out.bore_inch ? pt.bore * 25.4 : pt.bore;
          if (!(bore_mm > 0) || bore_mm > kMaxDiameterMm)
            Fail(l, 4, a,
                 "bore " + Num(pt.bore, 3) + " is outside the allowed range (0, " +
                     Num(out.bore_inch ? kMaxDiameterMm / 25.4 : kMaxDiameterMm, 0) + "] " +
                     (out.bore_inch ? "in" : "mm"));
        } else if (l.toks.size() > 4) {
          Fail(l, 4, a, "\"" + l.toks[4].s + "\" is not a bore (a number after x y z)");
        }
        if (a == "END-POINT") {
          pt.name = "end" + std::to_string(++c.end_count);
          c.ports.push_back(pt);
        } else {
          pt.name = "branch" + a.substr(6, 1);
          branches.push_back(pt);
        }
      } else if (a == "CENTRE-POINT") {
        if (c.centre)
          Fail(l, 0, a,
               "a second CENTRE-POINT in the " + kw + " at line " + std::to_string(c.line));
        c.centre = Point(l, a, sc);
        c.centre_line = l.no;
      } else if (a == "ANGLE") {
        c.angle = Number(l, 1, a, "angle in hundredths of a degree");
        c.angle_line = l.no;
      } else if (a == "BEND-RADIUS") {
        c.bend_radius = Number(l, 1, a, "bend radius") * sc;
        c.bend_radius_line = l.no;
      } else if (a == "R2_OUTER_DIAM") {
        c.od = Number(l, 1, a, "outside diameter, mm");
      } else if (a == "R2_WALL_THK") {
        c.wall = Number(l, 1, a, "wall thickness, mm");
      } else if (a == "FLAT-DIRECTION") {
        static const std::map<std::string, Vec3> kDirs = {
            {"UP", Vec3::UnitZ()},     {"DOWN", -Vec3::UnitZ()}, {"NORTH", Vec3::UnitY()},
            {"SOUTH", -Vec3::UnitY()}, {"EAST", Vec3::UnitX()},  {"WEST", -Vec3::UnitX()}};
        if (l.toks.size() >= 2) {
          auto it = kDirs.find(Upper(l.toks[1].s));
          if (it != kDirs.end()) {
            c.flat = it->second;
            c.flat_text = Upper(l.toks[1].s);
            c.flat_line = l.no;
          } else {
            out.warnings.push_back({file_,
                                    {l.no, l.toks[1].col},
                                    a,
                                    "\"" + l.toks[1].s +
                                        "\" is not a direction (allowed: UP, DOWN, NORTH, SOUTH, "
                                        "EAST, WEST); ignored"});
          }
        }
      }
    }
    for (auto& b : branches) c.ports.push_back(b);
    // Structure: what each kind of component needs.
    auto need = [&](bool ok, const std::string& what) {
      if (!ok)
        Fail(head, 0, kw,
             "the " + kw + " at line " + std::to_string(c.line) + " has " +
                 std::to_string(c.end_count) + " END-POINT(s), " + std::to_string(branches.size()) +
                 " BRANCH-POINT(s) and " + (c.centre ? "a" : "no") + " CENTRE-POINT; " + what +
                 " (is the file truncated?)");
    };
    switch (role) {
      case Role::kStraight:
        if (c.end_count == 1 && branches.empty()) {
          c.role = Role::kBlind;  // e.g. an INSTRUMENT-DIAL on a branch: it closes the line
          break;
        }
        need(c.end_count == 2 && branches.empty(), "it needs 2 END-POINTs");
        break;
      case Role::kReducer:
        need(c.end_count == 2 && branches.empty(), "it needs 2 END-POINTs");
        break;
      case Role::kCorner:
        need(c.end_count == 2 && c.centre.has_value(), "it needs 2 END-POINTs and a CENTRE-POINT");
        break;
      case Role::kJunction:
        need(c.centre.has_value() && c.ports.size() >= 3,
             "it needs a CENTRE-POINT and at least 3 END-/BRANCH-POINTs");
        break;
      case Role::kOlet:
        need(c.centre.has_value() && branches.size() == 1 && (c.end_count == 0 || c.end_count == 2),
             "it needs a CENTRE-POINT and a BRANCH1-POINT (and 0 or 2 END-POINTs)");
        break;
      case Role::kCap:
      case Role::kBlind:
        need((c.end_count == 1 || c.end_count == 2) && branches.empty(),
             "it needs 1 or 2 END-POINTs");
        break;
    }
    // A missing bore takes the component's other bore.
    double known = 0;
    for (const auto& p : c.ports)
      if (p.bore > 0 && known == 0) known = p.bore;
    for (auto& p : c.ports)
      if (p.bore == 0) {
        if (known == 0) {
          const Line* l = nullptr;
          for (size_t k = i + 1; k < j; ++k)
            if (lines_[k].no == p.line) l = &lines_[k];
          Fail(*l, 4, "END-POINT",
               "no bore on any end point of the " + kw + " at line " + std::to_string(c.line) +
                   " (a 4th value, the nominal bore)");
        }
        out.warnings.push_back(
            {file_,
             {p.line, 1},
             kw,
             "end point without a bore; used the component's other bore " + Num(known, 1)});
        p.bore = known;
      }
    return c;
  }

  std::string file_;
  std::vector<Line> lines_;
};

}  // namespace

Parsed ParseRecords(const std::string& file, std::vector<Line> lines) {
  return Parser(file, std::move(lines)).Run();
}

}  // namespace pipeclimb::pcf::detail
