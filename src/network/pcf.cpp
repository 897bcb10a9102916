#include "network/pcf.h"

#include "core/text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <unordered_map>

#include "network/json_doc.h"
#include "network/route.h"
#include "standards/standards.h"

namespace pipeclimb::network {
namespace {

using json = nlohmann::ordered_json;

std::string Num(double v, int decimals = 2) {
  // Absurd magnitudes are shown in 10 significant digits, never as hundreds of them.
  if (!std::isfinite(v) || std::abs(v) >= 1e12) return text::ShownNumber(v);
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(decimals);
  os << (std::abs(v) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : v);
  return os.str();
}

double Round6(double v) {
  double r = std::round(v * 1e6) / 1e6;
  return r == 0 ? 0.0 : r;  // no "-0"
}

json VecJ(const Vec3& v, int decimals = 6) {
  const double k = std::pow(10.0, decimals);
  json a = json::array();
  for (int i = 0; i < 3; ++i) {
    double r = std::round(v[i] * k) / k;
    a.push_back(r == 0 ? 0.0 : r);
  }
  return a;
}

// ---------------------------------------------------------------------------------------------
// Text: decoding, lines, tokens.

bool ValidUtf8(const std::string& s) {
  size_t i = 0;
  const size_t n = s.size();
  while (i < n) {
    const unsigned char c = s[i];
    size_t len = 0;
    if (c < 0x80) len = 1;
    else if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) len = 3;
    else if (c >= 0xF0 && c <= 0xF4) len = 4;
    else return false;
    if (i + len > n) return false;
    for (size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
    i += len;
  }
  return true;
}

std::string Latin1ToUtf8(const std::string& s) {
  std::string out;
  out.reserve(s.size() + s.size() / 8);
  for (unsigned char c : s) {
    if (c < 0x80) {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back(static_cast<char>(0xC0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    }
  }
  return out;
}

struct Tok {
  std::string s;
  int col = 1;  // 1-based character column
};

struct Line {
  int no = 0;
  bool indented = false;
  std::vector<Tok> toks;
};

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// Splits the decoded text into lines of tokens. Control characters other than tab are garbage:
// a located error.
std::vector<Line> Tokenize(const std::string& text, const std::string& file) {
  std::vector<Line> lines;
  const bool cr_only = text.find('\n') == std::string::npos && text.find('\r') != std::string::npos;
  const char eol = cr_only ? '\r' : '\n';
  size_t pos = 0;
  int no = 0;
  while (pos <= text.size()) {
    size_t end = text.find(eol, pos);
    if (end == std::string::npos) end = text.size();
    std::string_view l(text.data() + pos, end - pos);
    ++no;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    Line line;
    line.no = no;
    int col = 0;
    std::string cur;
    int cur_col = 0;
    for (size_t i = 0; i < l.size(); ++i) {
      unsigned char c = l[i];
      if ((c & 0xC0) != 0x80) ++col;  // count characters, not UTF-8 continuation bytes
      if (c == ' ' || c == '\t' || c == '\r') {
        if (!cur.empty()) line.toks.push_back({std::move(cur), cur_col});
        cur.clear();
        continue;
      }
      if (c < 0x20 || c == 0x7F) {
        std::ostringstream os;
        os << "control character 0x" << std::hex << std::uppercase << int(c)
           << " (not a text PCF file, or a damaged one)";
        throw InputError(file, {no, col}, "", os.str());
      }
      if (cur.empty()) cur_col = col;
      cur.push_back(static_cast<char>(c));
    }
    if (!cur.empty()) line.toks.push_back({std::move(cur), cur_col});
    line.indented = !l.empty() && (l[0] == ' ' || l[0] == '\t');
    if (!line.toks.empty()) lines.push_back(std::move(line));
    if (end == text.size()) break;
    pos = end + 1;
  }
  return lines;
}

// ---------------------------------------------------------------------------------------------
// Records and components.

enum class Role { kStraight, kCorner, kJunction, kOlet, kReducer, kCap, kBlind };

struct Port {
  Vec3 p = Vec3::Zero();
  double bore = 0;  // nominal, file units; 0 = not given
  int line = 0;
  std::string name;  // "end1", "end2", "branch1", ...
  int node = -1;
};

struct Component {
  std::string keyword;
  int line = 0;
  int pipeline = 0;
  Role role = Role::kStraight;
  std::vector<Port> ports;  // END-POINTs first, then BRANCHn-POINTs
  int end_count = 0;
  std::optional<Vec3> centre;
  int centre_line = 0;
  std::optional<double> angle;  // hundredths of a degree
  int angle_line = 0;
  std::optional<double> bend_radius;
  int bend_radius_line = 0;
  std::optional<double> od, wall;  // R2_OUTER_DIAM / R2_WALL_THK (mm)
  std::optional<Vec3> flat;
  std::string flat_text;
  int flat_line = 0;
  bool collapsed = false;  // a zero-length straight: ends in one joint
};

struct Pipeline {
  std::string name;
  int line = 0;
};

struct Parsed {
  double coord_scale = 1.0;  // to mm
  std::vector<int> first_col;  // by line number: the column of the line's first token
  bool bore_inch = false;
  std::vector<Pipeline> pipelines;
  std::vector<Component> comps;
  std::vector<Warning> warnings;
};

std::optional<Role> RoleOf(const std::string& kw) {
  static const std::map<std::string, Role> kRoles = {
      {"PIPE", Role::kStraight},        {"PIPE-FIXED", Role::kStraight},
      {"FLANGE", Role::kStraight},      {"VALVE", Role::kStraight},
      {"WELD", Role::kStraight},        {"GASKET", Role::kStraight},
      {"FILTER", Role::kStraight},      {"INSTRUMENT", Role::kStraight},
      {"INSTRUMENT-DIAL", Role::kStraight}, {"MISC-COMPONENT", Role::kStraight},
      {"COUPLING", Role::kStraight},    {"UNION", Role::kStraight},
      {"LAP-JOINT-STUB-END", Role::kStraight}, {"LAP-JOINT-RING", Role::kStraight},
      {"FLANGE-REDUCING-CONCENTRIC", Role::kReducer}, {"FLANGE-REDUCING-ECCENTRIC", Role::kReducer},
      {"TRAP", Role::kStraight},        {"SPECTACLE-BLIND", Role::kStraight},
      {"ELBOW", Role::kCorner},         {"BEND", Role::kCorner},
      {"VALVE-ANGLE", Role::kCorner},   {"INSTRUMENT-ANGLE", Role::kCorner},
      {"TEE", Role::kJunction},         {"TEE-SET-ON", Role::kJunction},
      {"TEE-STUB", Role::kJunction},    {"CROSS", Role::kJunction},
      {"Y-PIECE-FITTING", Role::kJunction}, {"BEND-TEED", Role::kJunction},
      {"ELBOW-TEED", Role::kJunction},  {"VALVE-3WAY", Role::kJunction},
      {"OLET", Role::kOlet},
      {"REDUCER-CONCENTRIC", Role::kReducer}, {"REDUCER-ECCENTRIC", Role::kReducer},
      {"CAP", Role::kCap},              {"FLANGE-BLIND", Role::kBlind}};
  auto it = kRoles.find(kw);
  if (it == kRoles.end()) return std::nullopt;
  return it->second;
}

bool IgnoredRecord(const std::string& kw) {
  static const char* kPrefixes[] = {"SUPPORT", "END-POSITION-", "END-CONNECTION-", "MESSAGE-",
                                    "ISOGEN-FILES", "UNITS-", "PIPELINE-REFERENCE", "MATERIAL",
                                    "ITEM-CODE", "TEXT", "FLOOR-SYMBOL", "INSULATION-SYMBOL",
                                    "SPOOL-IDENTIFIER", "WELD-"};
  for (const char* p : kPrefixes)
    if (kw.rfind(p, 0) == 0) return true;
  return false;
}

class Parser {
 public:
  Parser(const std::string& file, std::vector<Line> lines) : file_(file), lines_(std::move(lines)) {}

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
          Fail(l, 1, kw, "\"" + l.toks[1].s + "\" is not a unit pipeclimb reads (allowed: MM, INCH)");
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
              {file_, {l.no, 1}, kw,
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
    int col = tok < l.toks.size() ? l.toks[tok].col
                                  : (l.toks.empty() ? 1
                                                    : l.toks.back().col +
                                                          static_cast<int>(l.toks.back().s.size()) + 1);
    throw InputError(file_, {l.no, col}, field, msg);
  }

  double Number(const Line& l, size_t tok, const std::string& field, const std::string& what) const {
    if (tok >= l.toks.size())
      Fail(l, tok, field, "missing " + what + " (the line ends after " +
                              std::to_string(l.toks.size() - 1) + " value(s))");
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
            Fail(l, 4, a, "bore " + Num(pt.bore, 3) + " is outside the allowed range (0, " +
                              Num(out.bore_inch ? kMaxDiameterMm / 25.4 : kMaxDiameterMm, 0) +
                              "] " + (out.bore_inch ? "in" : "mm"));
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
        if (c.centre) Fail(l, 0, a, "a second CENTRE-POINT in the " + kw + " at line " + std::to_string(c.line));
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
            out.warnings.push_back({file_, {l.no, l.toks[1].col}, a,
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
      if (!ok) Fail(head, 0, kw, "the " + kw + " at line " + std::to_string(c.line) + " has " +
                                     std::to_string(c.end_count) + " END-POINT(s), " +
                                     std::to_string(branches.size()) + " BRANCH-POINT(s) and " +
                                     (c.centre ? "a" : "no") + " CENTRE-POINT; " + what +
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
          Fail(*l, 4, "END-POINT", "no bore on any end point of the " + kw + " at line " +
                                       std::to_string(c.line) + " (a 4th value, the nominal bore)");
        }
        out.warnings.push_back({file_, {p.line, 1}, kw,
                                "end point without a bore; used the component's other bore " +
                                    Num(known, 1)});
        p.bore = known;
      }
    return c;
  }

  std::string file_;
  std::vector<Line> lines_;
};

// ---------------------------------------------------------------------------------------------
// Bores: nominal size -> NPS -> pipe.

struct PipeSpec {
  json j;
  double id_mm = 0;
  std::string nps;
  double bore_r() const { return 0.5 * id_mm; }
};

// DN -> NPS (ISO 6708 / ASME B36.10M size designations).
const std::vector<std::pair<double, std::string>>& DnTable() {
  static const std::vector<std::pair<double, std::string>> t = {
      {6, "1/8"},   {8, "1/4"},     {10, "3/8"},   {15, "1/2"},  {20, "3/4"},  {25, "1"},
      {32, "1-1/4"}, {40, "1-1/2"}, {50, "2"},     {65, "2-1/2"}, {80, "3"},   {90, "3-1/2"},
      {100, "4"},   {125, "5"},     {150, "6"},    {200, "8"},   {250, "10"},  {300, "12"},
      {350, "14"},  {400, "16"},    {450, "18"},   {500, "20"},  {550, "22"},  {600, "24"},
      {650, "26"},  {700, "28"},    {750, "30"},   {800, "32"},  {850, "34"},  {900, "36"},
      {950, "38"},  {1000, "40"},   {1050, "42"},  {1100, "44"}, {1150, "46"}, {1200, "48"}};
  return t;
}

class Bores {
 public:
  Bores(const std::string& file, bool inch, std::string schedule, std::vector<Warning>* w)
      : file_(file), inch_(inch), schedule_(std::move(schedule)), warnings_(w) {}

  // The pipe for a port of component c.
  PipeSpec For(const Component& c, const Port& port) {
    const std::string key = Num(port.bore, 4) + (c.od && c.wall ? "|" + Num(*c.od, 4) + "|" + Num(*c.wall, 4) : "");
    auto [nps, how] = Nps(port.bore);
    const bool explicit_dims = c.od && c.wall && *c.wall > 0 && 2 * *c.wall < *c.od &&
                               *c.od <= kMaxDiameterMm && c.ports.size() >= 1 &&
                               std::all_of(c.ports.begin(), c.ports.end(),
                                           [&](const Port& p) { return p.bore == port.bore; });
    PipeSpec s;
    s.nps = nps;
    const std::string size = (inch_ ? Num(port.bore, 3) + " in" : Num(port.bore, port.bore == std::round(port.bore) ? 0 : 2) + " mm");
    if (explicit_dims) {
      s.id_mm = *c.od - 2 * *c.wall;
      s.j = {{"od_mm", Round6(*c.od)}, {"wall_mm", Round6(*c.wall)},
             {"label", (nps.empty() ? "bore " + size : "NPS " + nps) + ", OD " + Num(*c.od, 2) +
                           " x " + Num(*c.wall, 2) + " mm (R2_OUTER_DIAM/R2_WALL_THK)"}};
      return s;
    }
    if (nps.empty()) {
      if (!warned_.count(key)) {
        warned_.insert(key);
        warnings_->push_back({file_, {port.line, 1}, c.keyword,
                              "bore " + size + " is no DN, NPS or B36.10M outside diameter; read as "
                              "an inside diameter of " + Num(BoreMm(port.bore), 2) + " mm"});
      }
      s.id_mm = BoreMm(port.bore);
      s.j = {{"id_mm", Round6(s.id_mm)}, {"label", "bore " + size + " (unknown size, read as ID)"}};
      return s;
    }
    if (!how.empty() && !warned_.count(key)) {
      warned_.insert(key);
      warnings_->push_back({file_, {port.line, 1}, c.keyword, "bore " + size + " " + how});
    }
    std::string sched = schedule_;
    standards::PipeSize row;
    try {
      row = standards::LookupPipe(nps, sched);
      if (!(row.wall_mm > 0)) throw standards::StandardsError("no wall");
    } catch (const standards::StandardsError&) {
      sched = "STD";
      row = standards::LookupPipe(nps, sched);
      if (!warned_.count("sched" + nps)) {
        warned_.insert("sched" + nps);
        warnings_->push_back({file_, {port.line, 1}, c.keyword,
                              "ASME B36.10M has no Sch " + schedule_ + " for NPS " + nps +
                                  " (the file gives no wall); used STD"});
      }
    }
    s.id_mm = row.id_mm;
    s.j = {{"nps", nps}, {"schedule", row.schedule}};
    return s;
  }

  double BoreMm(double bore) const { return inch_ ? bore * 25.4 : bore; }

 private:
  // NPS for a nominal bore; `how` is non-empty when the reading needs saying.
  std::pair<std::string, std::string> Nps(double bore) const {
    const auto& list = standards::PipeNpsList();
    if (inch_) {
      for (const auto& n : list)
        if (std::abs(standards::NominalInches(n) - bore) < 0.01) return {n, ""};
      return {"", ""};
    }
    for (const auto& [dn, n] : DnTable())
      if (std::abs(dn - bore) < 0.01) return {n, ""};
    for (const auto& n : list)
      if (std::abs(standards::NominalInches(n) * 25.4 - bore) < 0.05) return {n, ""};
    for (const auto& n : list) {
      auto sch = standards::SchedulesFor(n);
      if (sch.empty()) continue;
      double od = standards::LookupPipe(n, sch.front()).od_mm;
      if (std::abs(od - bore) <= 0.01 * od)
        return {n, "is read as the outside diameter of NPS " + n + " (" + Num(od, 1) + " mm)"};
    }
    return {"", ""};
  }

  std::string file_;
  bool inch_;
  std::string schedule_;
  std::vector<Warning>* warnings_;
  std::set<std::string> warned_;
};

// ---------------------------------------------------------------------------------------------
// Graph.

struct Node {
  Vec3 p = Vec3::Zero();
  std::vector<std::pair<int, int>> ports;  // (component, port index)
  double gap = 0;
  int gap_line = 0;
};

struct Graph {
  std::vector<Node> nodes;
};

struct CellHash {
  size_t operator()(const std::array<long long, 3>& k) const {
    return std::hash<long long>()(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
  }
};

Graph BuildGraph(std::vector<Component>& comps, const std::vector<int>& selected, double tol) {
  Graph g;
  std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> cells;
  auto key = [&](const Vec3& p) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p.x() / tol)),
                                    static_cast<long long>(std::floor(p.y() / tol)),
                                    static_cast<long long>(std::floor(p.z() / tol))};
  };
  auto find_or_add = [&](const Vec3& p, int line) {
    auto k = key(p);
    int best = -1;
    double best_d = tol;
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = cells.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == cells.end()) continue;
          for (int n : it->second) {
            double d = (g.nodes[n].p - p).norm();
            if (d <= best_d) {
              best_d = d;
              best = n;
            }
          }
        }
    if (best >= 0) {
      if (best_d > g.nodes[best].gap) {
        g.nodes[best].gap = best_d;
        g.nodes[best].gap_line = line;
      }
      return best;
    }
    g.nodes.push_back({p, {}, 0, 0});
    cells[k].push_back(static_cast<int>(g.nodes.size()) - 1);
    return static_cast<int>(g.nodes.size()) - 1;
  };
  for (int ci : selected) {
    Component& c = comps[ci];
    if (c.role == Role::kOlet && c.end_count == 0) continue;  // an opening, placed later
    if ((c.role == Role::kStraight || c.role == Role::kOlet) && c.end_count == 2 &&
        (c.ports[0].p - c.ports[1].p).norm() < tol) {
      c.collapsed = true;  // zero-length PIPE / WELD: nothing between its neighbours
      continue;
    }
    for (size_t k = 0; k < c.ports.size(); ++k) {
      if (c.role == Role::kOlet && k >= 2) break;  // an olet's branch point is not a joint
      int n = find_or_add(c.ports[k].p, c.ports[k].line);
      c.ports[k].node = n;
      g.nodes[n].ports.push_back({ci, static_cast<int>(k)});
    }
  }
  return g;
}

// ---------------------------------------------------------------------------------------------
// The import.

struct Step {
  int comp = 0;
  int in = 0;    // port index entered through
  int out = -1;  // port index left through (-1: the route ends in this component)
};

struct BranchChoice {
  int line = 0;
  std::string port;  // "" = "the way that is not straight on"
  bool used = false;
};

class Importer {
 public:
  Importer(const std::string& file, const PcfOptions& opt) : file_(file), opt_(opt) {}

  PcfImport Run(const std::string& raw_text) {
    // Validate the options first: they are the user's input too.
    if (!(opt_.tolerance_mm >= 0.001) || opt_.tolerance_mm > 100)
      throw InputError("command line", {}, "--tolerance-mm",
                       Num(opt_.tolerance_mm, 4) + " is outside the allowed range [0.001, 100] mm");
    CheckSchedule();
    ParseBranches();

    std::string text = raw_text;
    if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
    if (!ValidUtf8(text)) text = Latin1ToUtf8(text);
    if (!LooksLikePcf(text))
      throw InputError(file_, {}, "",
                       "is not a piping PCF file: it has no ISOGEN-FILES, UNITS-BORE, UNITS-CO-ORDS or "
                       "PIPELINE-REFERENCE record (a .pcf can also be an FPGA pin file or a VPN "
                       "profile); a network file is JSON (pipeclimb-network/1)");
    Parser parser(file_, Tokenize(text, file_));
    parsed_ = parser.Run();
    warnings_ = parsed_.warnings;

    SelectPipeline();
    bores_.emplace(file_, parsed_.bore_inch, opt_.schedule, &warnings_);
    graph_ = BuildGraph(parsed_.comps, selected_, opt_.tolerance_mm);
    CollectEnds();
    CheckBendGeometry();
    std::vector<Step> path = ChooseRoute();
    ReportGraphWarnings(path);
    Emit(path);
    return Finish(path);
  }

 private:
  Component& C(int i) { return parsed_.comps[i]; }
  // A line of the file as a location: its first token's column.
  SourceLoc At(int line) const {
    const auto& fc = parsed_.first_col;
    return {line, line > 0 && line < static_cast<int>(fc.size()) ? fc[line] : 1};
  }
  const Port& P(const Step& s, int port) { return C(s.comp).ports[port]; }

  void CheckSchedule() {
    bool known = false;
    for (const auto& n : standards::PipeNpsList())
      for (const auto& s : standards::SchedulesFor(n))
        known = known || Upper(s) == Upper(opt_.schedule);
    if (!known) {
      std::set<std::string> all;
      for (const auto& n : standards::PipeNpsList())
        for (const auto& s : standards::SchedulesFor(n)) all.insert(s);
      std::string list;
      for (const auto& s : all) list += (list.empty() ? "" : ", ") + s;
      throw InputError("command line", {}, "--schedule",
                       "\"" + opt_.schedule + "\" is not an ASME B36.10M/B36.19M schedule (allowed: " +
                           list + ")");
    }
  }

  void ParseBranches() {
    static const std::regex re(R"(^([0-9]+)(?::(end1|end2|branch1|branch2|branch3|branch))?$)");
    for (const auto& b : opt_.branch) {
      std::smatch m;
      if (!std::regex_match(b, m, re))
        throw InputError("command line", {}, "--branch",
                         "\"" + b + "\" is not LINE or LINE:PORT (PORT: end1, end2, branch1, "
                                    "branch2, branch; LINE is the line of the TEE record)");
      BranchChoice c;
      c.line = std::stoi(m[1].str().substr(0, 9));
      c.port = m[2].matched ? m[2].str() : "";
      if (c.port == "branch") c.port = "";
      branches_.push_back(c);
    }
  }

  void SelectPipeline() {
    const auto& pl = parsed_.pipelines;
    std::string names;
    for (const auto& p : pl) names += (names.empty() ? "" : ", ") + ("\"" + p.name + "\"");
    int chosen = 0;
    if (opt_.pipeline == "all") {
      chosen = -1;
    } else if (!opt_.pipeline.empty()) {
      chosen = -2;
      for (size_t i = 0; i < pl.size(); ++i)
        if (pl[i].name == opt_.pipeline) chosen = static_cast<int>(i);
      if (chosen == -2)
        throw InputError("command line", {}, "--pipeline",
                         "\"" + opt_.pipeline + "\" is not a PIPELINE-REFERENCE in " + file_ +
                             " (allowed: " + (names.empty() ? "none" : names) + ", or all)");
    } else if (pl.size() > 1) {
      warnings_.push_back({file_, At(pl[0].line), "PIPELINE-REFERENCE",
                           "the file holds " + std::to_string(pl.size()) + " pipelines (" + names +
                               "); imported the first, \"" + pl[0].name +
                               "\" (choose with --pipeline NAME, or --pipeline all)"});
    }
    for (size_t i = 0; i < parsed_.comps.size(); ++i) {
      int p = parsed_.comps[i].pipeline;
      // Components before any PIPELINE-REFERENCE belong to the first pipeline.
      if (chosen == -1 || std::max(p, 0) == chosen) selected_.push_back(static_cast<int>(i));
    }
    pipeline_name_ = chosen == -1 ? "all" : (pl.empty() ? "(unnamed)" : pl[chosen].name);
    if (selected_.empty())
      throw InputError(file_, At(pl.empty() ? 0 : pl[std::max(chosen, 0)].line), "PIPELINE-REFERENCE",
                       "pipeline \"" + pipeline_name_ + "\" has no piping components (PIPE, ELBOW, "
                       "TEE, ...); nothing to route");
  }

  bool Closed(int ci) const {
    Role r = parsed_.comps[ci].role;
    return r == Role::kCap || r == Role::kBlind;
  }

  // Two ports at one joint connect when their bores match or one of them is a reducer's.
  bool Connectable(int ca, int pa, int cb, int pb) const {
    const Component& a = parsed_.comps[ca];
    const Component& b = parsed_.comps[cb];
    return std::abs(a.ports[pa].bore - b.ports[pb].bore) < 1e-6 || a.role == Role::kReducer ||
           b.role == Role::kReducer;
  }

  // Open ends: ports with nothing connectable at their joint (not caps or blinds).
  void CollectEnds() {
    for (size_t n = 0; n < graph_.nodes.size(); ++n) {
      const Node& node = graph_.nodes[n];
      for (auto [ci, k] : node.ports) {
        if (Closed(ci)) continue;
        bool joined = false;
        for (auto [cj, kj] : node.ports)
          if (cj != ci && Connectable(ci, k, cj, kj)) joined = true;
        if (joined) continue;
        const Component& c = parsed_.comps[ci];
        open_nodes_.push_back({ci, k});
        ends_.push_back({c.ports[k].line, c.line, c.keyword, node.p, c.ports[k].bore});
      }
    }
  }

  // The port a component is left through when entered at `in`.
  int ExitPort(int ci, int in, const Vec3& heading) {
    Component& c = C(ci);
    switch (c.role) {
      case Role::kCap:
      case Role::kBlind:
        return -1;
      case Role::kStraight:
      case Role::kReducer:
      case Role::kCorner:
      case Role::kOlet:
        return in == 0 ? 1 : 0;
      case Role::kJunction:
        break;
    }
    // A junction: the straightest way on, unless --branch names this one.
    std::vector<int> order;
    for (int k = 0; k < static_cast<int>(c.ports.size()); ++k)
      if (k != in) order.push_back(k);
    auto straightness = [&](int k) {
      Vec3 u = c.ports[k].p - *c.centre;
      return u.norm() > 1e-9 ? u.normalized().dot(heading) : -1.0;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return straightness(a) > straightness(b) + 1e-9; });
    for (auto& b : branches_) {
      if (b.line != c.line) continue;
      b.used = true;
      if (b.port.empty()) return order.size() > 1 ? order[1] : order[0];
      for (int k = 0; k < static_cast<int>(c.ports.size()); ++k)
        if (c.ports[k].name == b.port) {
          if (k == in)
            throw InputError("command line", {}, "--branch",
                             std::to_string(b.line) + ":" + b.port + ": the route enters the " +
                                 c.keyword + " at line " + std::to_string(c.line) +
                                 " through that port; name another");
          return k;
        }
      std::string list;
      for (const auto& p : c.ports) list += (list.empty() ? "" : ", ") + p.name;
      throw InputError("command line", {}, "--branch",
                       std::to_string(b.line) + ":" + b.port + ": the " + c.keyword + " at line " +
                           std::to_string(c.line) + " has no port " + b.port + " (allowed: " + list + ")");
    }
    return order[0];
  }

  // The direction a component is entered in: towards its corner or centre, else along it.
  Vec3 Heading(const Component& c, int in) const {
    const Vec3& a = c.ports[in].p;
    Vec3 d = Vec3::Zero();
    if (c.centre && (c.role == Role::kCorner || c.role == Role::kJunction)) d = *c.centre - a;
    if (d.norm() < 1e-9 && c.ports.size() >= 2) d = c.ports[in == 0 ? 1 : 0].p - a;
    return d.norm() > 1e-9 ? d.normalized() : Vec3::UnitX();
  }

  double StepLength(const Step& s) {
    const Component& c = C(s.comp);
    if (s.out < 0) return c.end_count == 2 ? (c.ports[0].p - c.ports[1].p).norm() : 0;
    if (c.centre && (c.role == Role::kCorner || c.role == Role::kJunction))
      return (c.ports[s.in].p - *c.centre).norm() + (c.ports[s.out].p - *c.centre).norm();
    return (c.ports[s.out].p - c.ports[s.in].p).norm();
  }

  struct WalkResult {
    std::vector<Step> path;
    double length = 0;
    int turns = 0;           // junctions left other than straight on
    bool clean_end = false;  // ends at an open end or a closed component
    std::vector<Warning> notes;
    std::vector<BranchChoice> branches;
  };

  // Walks from an open end along the straightest way (and the --branch choices). It stops where
  // the file's line turns without a fitting or the bore steps without a reducer.
  WalkResult Walk(std::pair<int, int> start) {
    WalkResult w;
    for (auto& b : branches_) b.used = false;
    std::vector<char> visited(parsed_.comps.size(), 0);
    auto [ci, in] = start;
    const double kInLine = std::cos(3.0 * M_PI / 180);
    std::optional<Vec3> axis;  // the pipe axis arriving at the current component
    while (true) {
      Component& c = C(ci);
      visited[ci] = 1;
      Vec3 heading = Heading(c, in);
      int out = ExitPort(ci, in, heading);
      Step s{ci, in, out};
      w.path.push_back(s);
      w.length += StepLength(s);
      if (out < 0) {
        w.clean_end = true;
        break;
      }
      const bool through_centre = c.centre && (c.role == Role::kCorner || c.role == Role::kJunction);
      Vec3 dir_out = c.ports[out].p - (through_centre ? *c.centre : c.ports[in].p);
      dir_out = dir_out.norm() > 1e-9 ? dir_out.normalized() : heading;
      if (c.role == Role::kReducer && axis) dir_out = *axis;  // its chord leans by the offset
      axis = dir_out;
      if (c.role == Role::kJunction && dir_out.dot(heading) < std::cos(2.0 * M_PI / 180)) ++w.turns;
      const int node_index = c.ports[out].node;
      const Node& node = graph_.nodes[node_index];
      int next = -1, next_port = -1;
      double best = -2;
      int step_line = 0;
      for (auto [cj, k] : node.ports) {
        if (cj == ci) continue;
        if (!Connectable(ci, out, cj, k)) {
          step_line = C(cj).line;
          continue;
        }
        // A reducer's chord leans by its offset: judge it by its leaning, not as a kink.
        double score = C(cj).role == Role::kReducer ? std::max(Heading(C(cj), k).dot(dir_out), 0.9999)
                                                   : Heading(C(cj), k).dot(dir_out);
        if (score > best) {
          best = score;
          next = cj;
          next_port = k;
        }
      }
      if (next < 0) {  // an open end
        w.clean_end = true;
        if (step_line)
          w.notes.push_back({file_, At(c.ports[out].line), c.keyword,
                             "the bore steps without a reducer here (into the component at line " +
                                 std::to_string(step_line) + "); the route ends here"});
        break;
      }
      const int at_line = c.ports[out].line;
      if (node.ports.size() > 2) {
        std::string lines;
        for (auto [cj, k] : node.ports) lines += (lines.empty() ? "" : ", ") + std::to_string(C(cj).line);
        w.notes.push_back({file_, At(at_line), c.keyword,
                           std::to_string(node.ports.size()) +
                               " components meet at this end point without a tee (lines " + lines +
                               "); the route takes the one most in line"});
      }
      if (best < kInLine) {
        w.notes.push_back({file_, At(at_line), c.keyword,
                           "the line turns " + Num(std::acos(std::clamp(best, -1.0, 1.0)) * 180 / M_PI, 1) +
                               "° at this end point without a bend (into the " + C(next).keyword +
                               " at line " + std::to_string(C(next).line) + "); the route ends here"});
        break;
      }
      if (visited[next]) {
        w.notes.push_back({file_, At(C(next).line), "route",
                           "the route comes back to the component at this line (a loop); it stops there"});
        break;
      }
      ci = next;
      in = next_port;
    }
    w.branches = branches_;
    return w;
  }

  std::vector<Step> ChooseRoute() {
    if (open_nodes_.empty()) {
      int line = parsed_.comps[selected_.front()].line;
      throw InputError(file_, At(line), "route",
                       "pipeline \"" + pipeline_name_ + "\" has no open end to start from (every end "
                       "is capped or joined; " + std::to_string(graph_.nodes.size()) + " joints)");
    }
    std::vector<std::pair<int, int>> starts;
    if (!opt_.start.empty()) {
      starts.push_back(FindStart());
    } else {
      starts = open_nodes_;
    }
    // Fewest turns at junctions (the straightest way along the runs), then the longest.
    std::optional<WalkResult> best;
    auto better = [](const WalkResult& a, const WalkResult& b) {
      if (a.turns != b.turns) return a.turns < b.turns;
      return a.length > b.length + 1e-6;
    };
    for (const auto& n : starts) {
      WalkResult w = Walk(n);
      PcfRoute r;
      r.start_line = C(w.path.front().comp).line;
      r.end_line = C(w.path.back().comp).line;
      r.components = static_cast<int>(w.path.size());
      r.turns = w.turns;
      r.length_mm = w.length;
      r.ends = w.clean_end ? "at an end" : (w.notes.empty() ? "" : w.notes.back().message);
      candidates_.push_back(r);
      if (!best || better(w, *best)) best = std::move(w);
    }
    branches_ = best->branches;
    route_length_ = best->length;
    for (auto& n : best->notes) warnings_.push_back(n);
    for (const auto& b : branches_)
      if (!b.used)
        warnings_.push_back({"command line", {}, "--branch",
                             std::to_string(b.line) + (b.port.empty() ? "" : ":" + b.port) +
                                 ": no junction at that line is on the route; ignored"});
    bool any_length = false;
    for (const auto& s : best->path) any_length = any_length || StepLength(s) > 0;
    if (!any_length)
      throw InputError(file_, At(C(best->path.front().comp).line), "route",
                       "the route from this line has no length");
    return best->path;
  }

  std::pair<int, int> FindStart() {
    std::string list;
    for (size_t i = 0; i < ends_.size() && i < 12; ++i)
      list += (list.empty() ? "" : ", ") + std::to_string(ends_[i].line) + " (" +
              ends_[i].component + " at " + Num(ends_[i].point_mm.x() / parsed_.coord_scale, 1) +
              "," + Num(ends_[i].point_mm.y() / parsed_.coord_scale, 1) + "," +
              Num(ends_[i].point_mm.z() / parsed_.coord_scale, 1) + ")";
    if (ends_.size() > 12) list += ", ...";
    static const std::regex line_re(R"(^[0-9]{1,9}$)");
    static const std::regex xyz_re(
        R"(^\s*([-+]?[0-9.eE+-]+)\s*,\s*([-+]?[0-9.eE+-]+)\s*,\s*([-+]?[0-9.eE+-]+)\s*$)");
    std::smatch m;
    if (std::regex_match(opt_.start, line_re)) {
      int line = std::stoi(opt_.start);
      for (size_t i = 0; i < ends_.size(); ++i)
        if (ends_[i].line == line || ends_[i].component_line == line) return open_nodes_[i];
      throw InputError("command line", {}, "--start",
                       opt_.start + " is not the line of an open end of pipeline \"" + pipeline_name_ +
                           "\" (allowed: " + list + ")");
    }
    if (std::regex_match(opt_.start, m, xyz_re)) {
      Vec3 q;
      for (int k = 0; k < 3; ++k) {
        char* e = nullptr;
        std::string s = m[k + 1].str();
        q[k] = std::strtod(s.c_str(), &e) * parsed_.coord_scale;
        if (*e != 0 || !std::isfinite(q[k]))
          throw InputError("command line", {}, "--start", "\"" + s + "\" is not a number");
      }
      int best = -1;
      double bd = std::max(opt_.tolerance_mm, 1.0);
      for (size_t i = 0; i < ends_.size(); ++i) {
        double d = (ends_[i].point_mm - q).norm();
        if (d <= bd) {
          bd = d;
          best = static_cast<int>(i);
        }
      }
      if (best >= 0) return open_nodes_[best];
      throw InputError("command line", {}, "--start",
                       opt_.start + " is not at an open end of pipeline \"" + pipeline_name_ +
                           "\" (allowed: one of the lines " + list + ", or its x,y,z)");
    }
    throw InputError("command line", {}, "--start",
                     "\"" + opt_.start + "\" is neither a line number nor x,y,z (open ends: " + list + ")");
  }

  // Every elbow and bend of the pipeline: ANGLE and BEND-RADIUS against the END-/CENTRE-POINTs.
  void CheckBendGeometry() {
    for (int ci : selected_) {
      const Component& c = C(ci);
      if (c.role != Role::kCorner || c.end_count != 2) continue;
      const Vec3 a = c.ports[0].p - *c.centre, b = c.ports[1].p - *c.centre;
      const double la = a.norm(), lb = b.norm();
      if (la < 1e-6 || lb < 1e-6) continue;
      const double cosab = std::clamp(a.dot(b) / (la * lb), -1.0, 1.0);
      if (cosab < -0.99999 || cosab > 0.99999) continue;  // reported where the route meets it
      const double deg = 180 - std::acos(cosab) * 180 / M_PI;
      const double R = 0.5 * (la + lb) / std::tan(0.5 * deg * M_PI / 180);
      const bool fitting = c.keyword == "ELBOW" || c.keyword == "BEND";
      if (fitting && std::abs(la - lb) > 0.01 + 1e-3 * std::max(la, lb))
        warnings_.push_back({file_, At(c.centre_line), c.keyword,
                             "its legs from the CENTRE-POINT differ (" + Num(la, 2) + " and " + Num(lb, 2) +
                                 " mm); the radius uses their mean"});
      if (c.angle && std::abs(*c.angle / 100.0 - deg) > 0.5) {
        const bool included = std::abs(*c.angle / 100.0 - (180 - deg)) <= 0.5;
        warnings_.push_back({file_, At(c.angle_line), "ANGLE",
                             Num(*c.angle, 0) + " (" + Num(*c.angle / 100.0, 2) + "°) disagrees with the " +
                                 c.keyword + " at line " + std::to_string(c.line) +
                                 ": its END-POINT/CENTRE-POINT geometry gives a " + Num(deg, 2) +
                                 "° turn (R " + Num(R, 2) + " mm)" +
                                 (included ? "; " + Num(*c.angle / 100.0, 2) +
                                                 "° is the angle between its legs (180° - the turn)"
                                           : "") +
                                 "; the geometry is used"});
      }
      if (c.bend_radius && std::abs(*c.bend_radius - R) > std::max(1.0, 0.01 * R))
        warnings_.push_back({file_, At(c.bend_radius_line), "BEND-RADIUS",
                             Num(*c.bend_radius, 2) + " mm disagrees with the " + c.keyword + " at line " +
                                 std::to_string(c.line) + ": its geometry gives R = " + Num(R, 2) +
                                 " mm for " + Num(deg, 2) + "°; the geometry is used"});
    }
  }

  void ReportGraphWarnings(const std::vector<Step>& path) {
    std::vector<char> on(parsed_.comps.size(), 0);
    for (const auto& s : path) on[s.comp] = 1;
    // Gaps at the route's joints.
    std::set<int> route_nodes;
    for (const auto& s : path)
      for (const auto& p : C(s.comp).ports)
        if (p.node >= 0) route_nodes.insert(p.node);
    for (int n : route_nodes) {
      const Node& node = graph_.nodes[n];
      if (node.gap > 0.01)
        warnings_.push_back({file_, At(node.gap_line), "END-POINT",
                             "a gap of " + Num(node.gap, 3) + " mm to the neighbouring component's end "
                             "(joined: within --tolerance-mm " + Num(opt_.tolerance_mm, 3) + ")"});
    }
    // Near misses between open ends: not joined.
    for (size_t i = 0; i < open_nodes_.size() && open_nodes_.size() <= 2000; ++i)
      for (size_t j = i + 1; j < open_nodes_.size(); ++j) {
        double d = (ends_[i].point_mm - ends_[j].point_mm).norm();
        if (d < 1e-9) continue;  // one joint: a bore step, reported on the route
        if (d < 10 * opt_.tolerance_mm)
          warnings_.push_back({file_, At(ends_[i].line), "END-POINT",
                               "open end " + Num(d, 3) + " mm from the open end at line " +
                                   std::to_string(ends_[j].line) + ": not joined (beyond --tolerance-mm " +
                                   Num(opt_.tolerance_mm, 3) + ")"});
      }
    // Components off the route, grouped by connected piece.
    std::vector<int> off;
    for (int ci : selected_)
      if (!on[ci] && !C(ci).collapsed && !(C(ci).role == Role::kOlet && C(ci).end_count == 0))
        off.push_back(ci);
    std::vector<char> seen(parsed_.comps.size(), 0);
    int groups = 0;
    for (int ci : off) {
      if (seen[ci]) continue;
      std::vector<int> stack{ci}, group;
      seen[ci] = 1;
      while (!stack.empty()) {
        int c = stack.back();
        stack.pop_back();
        group.push_back(c);
        for (const auto& p : C(c).ports)
          if (p.node >= 0)
            for (auto [cj, k] : graph_.nodes[p.node].ports)
              if (!seen[cj] && !on[cj]) {
                seen[cj] = 1;
                stack.push_back(cj);
              }
      }
      std::sort(group.begin(), group.end());
      ++groups;
      int first = C(group.front()).line, last = C(group.back()).line;
      warnings_.push_back({file_, At(first), C(group.front()).keyword,
                           std::to_string(group.size()) + " component(s) off the route (lines " +
                               std::to_string(first) + (last != first ? "-" + std::to_string(last) : "") +
                               "); pick another route with --start or --branch"});
    }
    off_groups_ = groups;
  }

  // --- emission -----------------------------------------------------------------------------

  struct Opening {
    double pos = 0;  // along the pending straight from its start
    Vec3 toward = Vec3::Zero();
    double outlet = 0;
    PipeSpec pipe;
    int line = 0;
  };

  struct Emitted {
    json fitting;
    int line = 0;
  };

  void AddFitting(json f, int line, const std::string& source) {
    f["source"] = source;
    fittings_.push_back({std::move(f), line});
  }

  std::string Src(const Component& c) const { return "PCF line " + std::to_string(c.line) + ": " + c.keyword; }

  // The pipe a fitting needs, with "pipe" set when it differs from the running one.
  void WithPipe(json& f, const PipeSpec& p) {
    if (p.j != current_.j) f["pipe"] = p.j;
  }

  void StartPending(const PipeSpec& pipe) {
    pending_ = true;
    pend_pipe_ = pipe;
    pend_len_ = 0;
    pend_p0_ = p_;
    pend_lines_.clear();
    pend_open_.clear();
  }

  void Extend(const PipeSpec& pipe, double len, int line) {
    if (!pending_ || pipe.j != pend_pipe_.j) {
      Flush();
      StartPending(pipe);
    }
    pend_len_ += len;
    p_ += len * d_;
    if (pend_lines_.empty() || pend_lines_.back() != line) pend_lines_.push_back(line);
  }

  // Moves the route's end back by `delta` along the pending straight (a fitting needs the room).
  void Trim(double delta, const Component& c, const std::string& why) {
    if (delta <= 1e-6) return;
    double avail = pending_ ? pend_len_ : 0;
    double t = std::min(delta, avail);
    if (pending_) {
      pend_len_ -= t;
      p_ -= t * d_;
    }
    if (delta - t > 0.01)
      warnings_.push_back({file_, At(c.line), c.keyword,
                           why + "; " + Num(delta - t, 2) + " mm more than the straight before it, so "
                           "the route runs that much beyond the file's points"});
  }

  void Flush() {
    if (!pending_) return;
    pending_ = false;
    std::sort(pend_open_.begin(), pend_open_.end(), [](const Opening& a, const Opening& b) { return a.pos < b.pos; });
    std::string src = "PCF line";
    if (pend_lines_.size() > 1) src += "s";
    for (size_t i = 0; i < pend_lines_.size() && i < 6; ++i) src += (i ? ", " : " ") + std::to_string(pend_lines_[i]);
    if (pend_lines_.size() > 6) src += ", ... (" + std::to_string(pend_lines_.size()) + " components)";
    src += pend_lines_.size() > 1 ? ": straight run" : ": straight";
    int line = pend_lines_.empty() ? 0 : pend_lines_.front();
    double cursor = 0;
    auto pipe_piece = [&](double len) {
      if (len < kMinLengthMm) return;  // within the joint tolerance: no fitting of 10 µm
      json f = {{"type", "pipe"}, {"length_mm", Round6(len)}};
      WithPipe(f, pend_pipe_);
      AddFitting(std::move(f), line, src);
    };
    for (const Opening& o : pend_open_) {
      const double c = std::max(o.pipe.bore_r(), 1.0);
      double start = o.pos - c;
      if (start < cursor) start = cursor;
      if (start + 2 * c > pend_len_) start = pend_len_ - 2 * c;
      if (start < cursor - 1e-9) {
        warnings_.push_back({file_, At(o.line), "OLET",
                             "no room for its opening on the straight (" + Num(pend_len_, 1) +
                                 " mm, next to another opening or a fitting); not modelled"});
        continue;
      }
      if (std::abs(start + c - o.pos) > 0.5)
        warnings_.push_back({file_, At(o.line), "OLET",
                             "its opening is moved " + Num(start + c - o.pos, 1) +
                                 " mm along the pipe to fit on the straight"});
      pipe_piece(start - cursor);
      json f = {{"type", "tee"},
                {"branch_toward", VecJ(o.toward, 9)},
                {"branch", o.pipe.j},
                {"center_to_end_mm", Round6(c)},
                {"outlet_mm", Round6(std::max(o.outlet, pend_pipe_.bore_r() + 1e-3))},
                {"follow", "run"}};
      WithPipe(f, pend_pipe_);
      AddFitting(std::move(f), o.line, "PCF line " + std::to_string(o.line) + ": OLET (branch opening)");
      cursor = start + 2 * c;
    }
    pipe_piece(pend_len_ - cursor);
  }

  // Openings (olets) on the route's straights: component index of the host step -> olets.
  void PlaceOlets(const std::vector<Step>& path) {
    for (int ci : selected_) {
      const Component& o = C(ci);
      if (o.role != Role::kOlet) continue;
      int host = -1;
      for (size_t si = 0; si < path.size(); ++si) {
        const Step& s = path[si];
        const Component& h = C(s.comp);
        if (s.out < 0 || !(h.role == Role::kStraight || (h.role == Role::kOlet && h.end_count == 2))) continue;
        if (s.comp == ci) {
          host = static_cast<int>(si);
          break;
        }
        Vec3 a = h.ports[s.in].p, b = h.ports[s.out].p;
        Vec3 ab = b - a;
        double L = ab.norm();
        if (L < 1e-9) continue;
        double t = (*o.centre - a).dot(ab) / L;
        double r = (*o.centre - a - t * ab / L).norm();
        double rb = bores_->For(h, h.ports[s.in]).bore_r();
        if (t >= -opt_.tolerance_mm && t <= L + opt_.tolerance_mm && r <= std::max(rb, opt_.tolerance_mm)) {
          host = static_cast<int>(si);
          break;
        }
      }
      if (host < 0) {
        if (o.end_count == 0)
          warnings_.push_back({file_, At(o.line), "OLET",
                               "its CENTRE-POINT is on no straight of the route; its branch opening is "
                               "off the route"});
        continue;
      }
      olets_[host].push_back(ci);
      olets_on_route_.insert(ci);
    }
  }

  void Emit(const std::vector<Step>& path) {
    PlaceOlets(path);
    const Step& first = path.front();
    const Component& c0 = C(first.comp);
    start_ = graph_.nodes[c0.ports[first.in].node].p;
    start_dir_ = Heading(c0, first.in);
    p_ = start_;
    d_ = start_dir_;
    current_ = bores_->For(c0, c0.ports[first.in]);
    first_pipe_ = current_;
    for (size_t si = 0; si < path.size(); ++si) {
      const Step& s = path[si];
      Component& c = C(s.comp);
      const Port& in = c.ports[s.in];
      PipeSpec pin = bores_->For(c, in);
      if (s.out < 0) {
        EmitEnd(c, pin);
        break;
      }
      const Port& out = c.ports[s.out];
      PipeSpec pout = bores_->For(c, out);
      const Vec3 target = graph_.nodes[out.node].p;
      switch (c.role) {
        case Role::kStraight:
        case Role::kOlet:
          if (std::abs(pin.id_mm - pout.id_mm) > 1e-6) {
            EmitReducer(c, pin, pout, target, s);
          } else {
            EmitStraight(c, pin, target, si);
          }
          break;
        case Role::kReducer:
          if (std::abs(pin.id_mm - pout.id_mm) <= 1e-6) {
            warnings_.push_back({file_, At(c.line), c.keyword,
                                 "both ends have the same bore; read as a straight"});
            EmitStraight(c, pin, target, si);
          } else {
            EmitReducer(c, pin, pout, target, s);
          }
          break;
        case Role::kCorner:
          EmitCorner(c, s, pin, pout, target);
          break;
        case Role::kJunction:
          EmitJunction(c, s, pin, pout, target);
          break;
        case Role::kCap:
        case Role::kBlind:
          EmitEnd(c, pin);
          break;
      }
      expected_.push_back({p_, target, out.line});
      if (c.role == Role::kCap || c.role == Role::kBlind) break;
    }
    Flush();
  }

  void EmitStraight(const Component& c, const PipeSpec& pipe, const Vec3& target, size_t si) {
    Vec3 v = target - p_;
    // A slight kink at the joint (sloped pipelines, small field deflections): a gentle bend.
    const double kink = v.norm() > 1e-6 ? std::acos(std::clamp(v.normalized().dot(d_), -1.0, 1.0)) : 0;
    if (kink > 0.01 * M_PI / 180 && kink < 3.5 * M_PI / 180 && v.norm() > 1.0) {
      const double R = 6 * pipe.bore_r();
      const double T = R * std::tan(0.5 * kink);
      const Vec3 u = v.normalized();
      warnings_.push_back({file_, At(c.line), c.keyword,
                           "the line kinks " + Num(kink * 180 / M_PI, 2) + "° where it starts, without a "
                           "fitting; modelled as a bend of R = " + Num(R, 1) + " mm (3 x bore)"});
      const Vec3 corner = p_;
      Trim(T, c, "the kink's bend (tangent " + Num(T, 1) + " mm) is longer than the straight before it");
      Flush();
      json f = {{"type", "bend"}, {"angle_deg", Round6(kink * 180 / M_PI)}, {"radius_mm", Round6(R)},
                {"toward", VecJ(u, 12)}};
      WithPipe(f, pipe);
      AddFitting(std::move(f), c.line, Src(c) + " (kink at its start)");
      Vec3 n = (u - u.dot(d_) * d_).normalized();
      p_ += R * std::sin(kink) * d_ + R * (1 - std::cos(kink)) * n;
      d_ = u;
      (void)corner;
      v = target - p_;
    }
    double L = v.dot(d_);
    double lateral = (v - L * d_).norm();
    if (lateral > std::max(opt_.tolerance_mm, 0.5) && c.keyword != "WELD")
      warnings_.push_back({file_, At(c.line), c.keyword,
                           "ends " + Num(lateral, 2) + " mm off the route's axis (the file's line "
                           "turns " + Num(std::atan2(lateral, std::max(L, 1e-9)) * 180 / M_PI, 2) +
                           "° here without a bend); the route goes straight on"});
    if (L < -opt_.tolerance_mm)
      warnings_.push_back({file_, At(c.line), c.keyword,
                           "lies " + Num(-L, 2) + " mm behind the route's end (the fitting before it "
                           "needed more room); skipped"});
    double Lu = std::max(L, 0.0);
    Extend(pipe, Lu, c.line);
    auto it = olets_.find(static_cast<int>(si));
    if (it != olets_.end())
      for (int oi : it->second) {
        const Component& o = C(oi);
        Vec3 toward = o.ports.back().p - *o.centre;
        Vec3 perp = toward - toward.dot(d_) * d_;
        if (perp.norm() < 1e-6) {
          warnings_.push_back({file_, At(o.line), "OLET", "its branch runs along the pipe; not modelled"});
          continue;
        }
        double ang = std::acos(std::clamp(toward.normalized().dot(d_), -1.0, 1.0)) * 180 / M_PI;
        if (std::abs(ang - 90) > 5)
          warnings_.push_back({file_, At(o.line), "OLET",
                               "branch at " + Num(ang, 1) + "° to the pipe, modelled as perpendicular"});
        Opening op;
        op.pos = (*o.centre - pend_p0_).dot(d_);
        op.toward = perp.normalized();
        op.outlet = toward.norm();
        op.pipe = bores_->For(o, o.ports.back());
        op.line = o.line;
        if (op.pipe.id_mm > pend_pipe_.id_mm) {
          warnings_.push_back({file_, At(o.line), "OLET",
                               "branch bore larger than the pipe's; modelled with the pipe's bore"});
          op.pipe = pend_pipe_;
        }
        pend_open_.push_back(op);
      }
  }

  void EmitReducer(const Component& c, const PipeSpec& pin, const PipeSpec& pout, const Vec3& target,
                   const Step& s) {
    Flush();
    Vec3 v = target - p_;
    double L = v.dot(d_);
    if (L < 1.0) {
      warnings_.push_back({file_, At(c.line), c.keyword,
                           "is " + Num(L, 2) + " mm long along the route; modelled 1 mm long"});
      L = 1.0;
    }
    Vec3 chord = c.ports[s.out].p - c.ports[s.in].p;
    Vec3 lateral = chord - chord.dot(d_) * d_;
    json f = {{"type", "reducer"}, {"to", pout.j}, {"length_mm", Round6(L)}};
    const double dr = pin.bore_r() - pout.bore_r();
    bool ecc = c.keyword.find("ECCENTRIC") != std::string::npos;
    if (ecc && lateral.norm() > 0.5 && std::abs(dr) > 1e-6) {
      Vec3 flat = (dr > 0 ? 1.0 : -1.0) * lateral.normalized();
      if (c.flat && c.flat->dot(flat) < 0.5)
        warnings_.push_back({file_, At(c.flat_line), "FLAT-DIRECTION",
                             c.flat_text + " disagrees with the end points (their offset keeps the " +
                                 "side towards " + Num(flat.x(), 2) + "," + Num(flat.y(), 2) + "," +
                                 Num(flat.z(), 2) + " in line); the end points are used"});
      f["kind"] = "eccentric";
      f["flat"] = VecJ(flat, 9);
      const double off = std::min(lateral.norm(), std::max(pin.bore_r(), pout.bore_r()));
      if (std::abs(off - std::abs(dr)) > 1e-3) f["offset_mm"] = Round6(off);
      p_ += L * d_ + (dr > 0 ? off : -off) * flat;
    } else {
      if (ecc)
        warnings_.push_back({file_, At(c.line), c.keyword,
                             "its END-POINTs are on one axis (no offset)" +
                                 std::string(c.flat ? " though FLAT-DIRECTION says " + c.flat_text : "") +
                                 "; modelled as concentric, following the end points"});
      f["kind"] = "concentric";
      p_ += L * d_;
    }
    WithPipe(f, pin);
    current_ = pout;
    AddFitting(std::move(f), c.line, Src(c));
  }

  // A bend through the corner `cp` from the current direction towards `b_dir` (unit), with
  // tangent legs |a|, |b| in the file.
  void EmitBend(const Component& c, const PipeSpec& pipe, const Vec3& cp, const Vec3& a, const Vec3& b,
                bool sharp_ok, const std::string& what) {
    const double la = a.norm(), lb = b.norm();
    const double theta_geom = M_PI - std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
    const Vec3 bh = b.normalized();
    const double theta = std::acos(std::clamp(d_.dot(bh), -1.0, 1.0));
    const double deg = theta * 180 / M_PI, deg_geom = theta_geom * 180 / M_PI;
    if (std::abs(deg - deg_geom) > 0.5)
      warnings_.push_back({file_, At(c.line), c.keyword,
                           "the route arrives at " + Num(std::abs(deg - deg_geom), 2) +
                               "° to its first leg (END-POINT to CENTRE-POINT); it turns " + Num(deg, 2) +
                               "° onto its second leg instead of the " + Num(deg_geom, 2) + "° its points give"});
    double R = 0.5 * (la + lb) / std::tan(0.5 * theta_geom);
    const double rmin = 1.01 * pipe.bore_r();
    std::string src = Src(c);
    if (R < rmin) {
      if (!sharp_ok)
        warnings_.push_back({file_, At(c.line), c.keyword,
                             "radius " + Num(R, 2) + " mm is not larger than the bore radius " +
                                 Num(pipe.bore_r(), 2) + " mm; modelled with R = " + Num(rmin, 2) +
                                 " mm (1.01 x bore radius)"});
      else
        warnings_.push_back({file_, At(c.line), c.keyword,
                             what + " turns " + Num(deg, 1) + "° at its CENTRE-POINT (a mitre, R = " +
                                 Num(R, 1) + " mm); modelled as a bend of R = " + Num(rmin, 2) +
                                 " mm (1.01 x bore radius), the tightest the model bends; no tracked robot "
                                 "passes a mitre"});
      R = rmin;
      src += " (radius raised to 1.01 x bore radius)";
    }
    const double T = R * std::tan(0.5 * theta);
    // Put the bend's corner on the file's CENTRE-POINT (projected on the route's line).
    const double to_corner = (cp - p_).dot(d_);
    const double delta = T - to_corner;
    if (delta > 0)
      Trim(delta, c, "its tangent length " + Num(T, 1) + " mm is longer than the straight before it");
    else if (-delta > 1e-3)
      Extend(current_pipe_for_gap(pipe), -delta, c.line);
    Flush();
    if (deg < kMinBendDeg) return;  // a turn this small is a straight
    json f = {{"type", "bend"}, {"angle_deg", Round6(std::min(deg, 180.0))}, {"radius_mm", Round6(R)},
              {"toward", VecJ(bh, 9)}};
    WithPipe(f, pipe);
    AddFitting(std::move(f), c.line, src);
    // Advance along the arc.
    Vec3 n = (bh - bh.dot(d_) * d_).normalized();
    p_ += R * std::sin(theta) * d_ + R * (1 - std::cos(theta)) * n;
    d_ = bh;
  }

  PipeSpec current_pipe_for_gap(const PipeSpec& fallback) const { return pending_ ? pend_pipe_ : fallback; }

  void EmitCorner(const Component& c, const Step& s, const PipeSpec& pin, const PipeSpec& pout,
                  const Vec3& target) {
    Vec3 a = c.ports[s.in].p - *c.centre, b = c.ports[s.out].p - *c.centre;
    if (a.norm() < 1e-6 || b.norm() < 1e-6 || a.normalized().dot(b.normalized()) < -0.99999) {
      // End points in line with the centre: no turn (e.g. a valve written as a BEND).
      if (a.norm() >= 1e-6 && b.norm() >= 1e-6)
        warnings_.push_back({file_, At(c.line), c.keyword,
                             "its END-POINTs are in line with its CENTRE-POINT (no turn); read as a straight"});
      else
        warnings_.push_back({file_, At(c.centre_line), "CENTRE-POINT",
                             "coincides with an END-POINT of the " + c.keyword + "; read as a straight"});
      if (std::abs(pin.id_mm - pout.id_mm) > 1e-6)
        EmitReducer(c, pin, pout, target, s);
      else
        EmitStraight(c, pin, target, static_cast<size_t>(-1));
      return;
    }
    if (a.normalized().dot(b.normalized()) > 0.99999)
      throw InputError(file_, At(c.centre_line), "CENTRE-POINT",
                       "both END-POINTs of the " + c.keyword + " at line " + std::to_string(c.line) +
                           " lie on one side of it: a 180° turn cannot be written with a corner");
    if (std::abs(pin.id_mm - pout.id_mm) > 1e-6)
      warnings_.push_back({file_, At(c.line), c.keyword,
                           "its ends have different bores; modelled with the inlet's bore"});
    const bool sharp = c.keyword == "VALVE-ANGLE" || c.keyword == "INSTRUMENT-ANGLE";
    if (sharp)
      warnings_.push_back({file_, At(c.line), c.keyword,
                           "an angle valve: modelled as a bend through its CENTRE-POINT (its body turns "
                           "sharply inside)"});
    EmitBend(c, pin, *c.centre, a, b, sharp, "the angle valve's body");
  }

  void EmitJunction(const Component& c, const Step& s, const PipeSpec& pin, const PipeSpec& pout,
                    const Vec3& target) {
    (void)target;
    const Vec3 cp = *c.centre;
    Vec3 a = c.ports[s.in].p - cp, b = c.ports[s.out].p - cp;
    if (a.norm() < 1e-6 || b.norm() < 1e-6)
      throw InputError(file_, At(c.centre_line), "CENTRE-POINT",
                       "coincides with a port of the " + c.keyword + " at line " + std::to_string(c.line));
    const Vec3 bh = b.normalized();
    const double turn = std::acos(std::clamp(d_.dot(bh), -1.0, 1.0)) * 180 / M_PI;
    // The other ports, largest bore first: the branch opening(s) of a run-through.
    std::vector<int> others;
    for (int k = 0; k < static_cast<int>(c.ports.size()); ++k)
      if (k != s.in && k != s.out) others.push_back(k);
    std::stable_sort(others.begin(), others.end(),
                     [&](int x, int y) { return c.ports[x].bore > c.ports[y].bore; });
    if (turn < 2.0) {
      // Straight through: a tee on the run, the other port its branch opening.
      const int k = others.front();
      PipeSpec pb = bores_->For(c, c.ports[k]);
      Vec3 tow = c.ports[k].p - cp;
      Vec3 perp = tow - tow.dot(d_) * d_;
      if (perp.norm() < 1e-6) {
        warnings_.push_back({file_, At(c.line), c.keyword, "its branch runs along the run; read as a straight"});
        EmitStraight(c, pin, c.ports[s.out].p, static_cast<size_t>(-1));
        return;
      }
      double ang = std::acos(std::clamp(tow.normalized().dot(d_), -1.0, 1.0)) * 180 / M_PI;
      if (std::abs(ang - 90) > 5)
        warnings_.push_back({file_, At(c.line), c.keyword,
                             "its branch leaves at " + Num(ang, 1) + "° to the run; modelled as perpendicular"});
      if (others.size() > 1)
        warnings_.push_back({file_, At(c.line), c.keyword,
                             std::to_string(others.size()) + " branches; the largest is modelled as the opening"});
      if (c.keyword != "TEE" && c.keyword != "TEE-SET-ON" && c.keyword != "TEE-STUB" && c.keyword != "CROSS")
        warnings_.push_back({file_, At(c.line), c.keyword, "read as a tee on the run (straight through)"});
      if (pb.id_mm > pin.id_mm) {
        warnings_.push_back({file_, At(c.line), c.keyword,
                             "the route runs through its smaller bore; the branch opening is modelled with the run's bore"});
        pb = pin;
      }
      double C = std::min(a.norm(), b.norm());
      std::string src = Src(c);
      if (C < pb.bore_r()) {
        warnings_.push_back({file_, At(c.line), c.keyword,
                             "its run is " + Num(a.norm() + b.norm(), 1) + " mm long, shorter than its branch bore (" +
                                 Num(2 * pb.bore_r(), 1) + " mm); modelled with centre-to-end " +
                                 Num(pb.bore_r(), 1) + " mm (the pipes either side are shortened)"});
        C = pb.bore_r();
        src += " (centre-to-end raised to the branch bore radius)";
      }
      const double to_centre = (cp - p_).dot(d_);
      const double delta = C - to_centre;
      if (delta > 0)
        Trim(delta, c, "its centre-to-end " + Num(C, 1) + " mm is longer than the straight before it");
      else if (-delta > 1e-3)
        Extend(current_pipe_for_gap(pin), -delta, c.line);
      Flush();
      json f = {{"type", "tee"},
                {"branch_toward", VecJ(perp.normalized(), 9)},
                {"branch", pb.j},
                {"center_to_end_mm", Round6(C)},
                {"outlet_mm", Round6(std::max(tow.norm(), pin.bore_r() + 1e-3))},
                {"follow", "run"}};
      WithPipe(f, pin);
      AddFitting(std::move(f), c.line, src);
      p_ += 2 * C * d_;
      if (std::abs(pin.id_mm - pout.id_mm) > 1e-6)
        warnings_.push_back({file_, At(c.line), c.keyword, "its run ends have different bores; modelled with the inlet's"});
      return;
    }
    if (std::abs(turn - 90) <= 10) {
      // Into the branch (or out of it): a tee followed into its branch.
      PipeSpec pb = pout;
      if (pb.id_mm > pin.id_mm + 1e-9) {
        warnings_.push_back({file_, At(c.line), c.keyword,
                             "the route turns from a smaller into a larger bore; the turn is modelled with the "
                             "smaller bore"});
        pb = pin;
      }
      Vec3 perp = bh - bh.dot(d_) * d_;
      double C = std::max(a.norm(), pb.bore_r());
      double M = std::max(b.norm(), pin.bore_r() + 1e-3);
      const double delta = C - (cp - p_).dot(d_);
      if (delta > 0) Trim(delta, c, "its centre-to-end is longer than the straight before it");
      else if (-delta > 1e-3) Extend(current_pipe_for_gap(pin), -delta, c.line);
      Flush();
      json f = {{"type", "tee"},
                {"branch_toward", VecJ(perp.normalized(), 9)},
                {"branch", pb.j},
                {"center_to_end_mm", Round6(C)},
                {"outlet_mm", Round6(M)},
                {"follow", "branch"}};
      WithPipe(f, pin);
      AddFitting(std::move(f), c.line, Src(c) + " (turning into " + c.ports[s.out].name + ")");
      current_ = pb;
      p_ += C * d_ + M * perp.normalized();
      d_ = perp.normalized();
      return;
    }
    EmitBend(c, pin, cp, a, b, true, "the " + c.keyword + "'s way from " + c.ports[s.in].name + " to " + c.ports[s.out].name);
    if (!others.empty())
      warnings_.push_back({file_, At(c.line), c.keyword,
                           "the opening of its other port(s) at the turn is not modelled"});
  }

  void EmitEnd(const Component& c, const PipeSpec& pipe) {
    // A cap or blind flange: the route ends closed.
    double len = c.end_count == 2 ? (c.ports[0].p - c.ports[1].p).norm() : 0;
    std::string src = Src(c);
    double E = 0;
    if (c.role == Role::kCap) {
      E = len;
      if (E <= 0 && !pipe.nps.empty())
        if (auto e = standards::FindFitting(pipe.nps, "cap", "E")) {
          E = e->mm;
          src += " (length E from ASME B16.9)";
        }
      if (E < 0.5 * pipe.bore_r()) {
        E = 0.5 * pipe.bore_r();
        src += " (length raised to its dished head, bore radius / 2)";
      }
    } else {
      // A flat plate: a cap whose dished head starts at the flange's face.
      E = 0.5 * pipe.bore_r();
      src += std::string(" (") + (c.keyword == "FLANGE-BLIND" ? "blind flange" : "closed end") +
             ": a cap whose head starts at its face)";
    }
    Flush();
    json f = {{"type", "cap"}, {"length_mm", Round6(E)}};
    WithPipe(f, pipe);
    AddFitting(std::move(f), c.line, src);
    end_closed_ = true;
  }

  // --- result -------------------------------------------------------------------------------

  PcfImport Finish(const std::vector<Step>& path) {
    PcfImport out;
    for (const auto& p : parsed_.pipelines) out.pipelines.push_back({p.name, p.line});
    out.pipeline = pipeline_name_;
    for (int ci : selected_) out.components += !C(ci).collapsed;
    std::set<int> on;
    for (const auto& s : path) on.insert(s.comp);
    out.route_components = static_cast<int>(on.size() + olets_on_route_.size());
    out.open_ends = ends_;
    out.routes = candidates_;
    for (int ci : selected_) {
      const Component& c = C(ci);
      if (c.role != Role::kJunction) continue;
      PcfJunction j{c.line, c.keyword, {}, on.count(ci) > 0};
      for (const auto& p : c.ports) j.ports.push_back(p.name);
      out.junctions.push_back(j);
    }
    out.start_line = C(path.front().comp).line;
    out.end_line = C(path.back().comp).line;
    out.route_length_estimate_mm = route_length_;
    if (fittings_.empty())
      throw InputError(file_, At(out.start_line), "route", "the route has no length");

    const std::string stem = std::filesystem::path(file_).filename().string();
    json doc;
    doc["format"] = "pipeclimb-network/1";
    doc["name"] = pipeline_name_ + " (" + stem + ")";
    std::ostringstream desc;
    desc << "Imported from the PCF file " << stem << ", pipeline " << pipeline_name_ << ": the route from the "
         << C(path.front().comp).keyword << " at line " << out.start_line << " to the " << C(path.back().comp).keyword
         << " at line " << out.end_line << " (" << out.route_components << " of " << out.components
         << " components" << (end_closed_ ? ", ending closed" : "") << ").";
    doc["description"] = desc.str();
    doc["pipe"] = first_pipe_.j;
    doc["start"] = {{"point_mm", VecJ(start_)}, {"direction", VecJ(start_dir_, 12)}};
    doc["route"] = json::array();
    std::vector<int> lines;
    for (auto& e : fittings_) {
      doc["route"].push_back(e.fitting);
      lines.push_back(e.line);
    }
    out.document = doc;

    // Validate through the ordinary network reader; locations then point into the PCF.
    auto line_of = [&](const std::string& field) {
      static const std::regex re(R"(^route\[([0-9]+)\])");
      std::smatch m;
      if (std::regex_search(field, m, re)) {
        size_t i = std::stoul(m[1].str());
        if (i < lines.size()) return lines[i];
      }
      return out.start_line;
    };
    Network net;
    try {
      net = ReadNetwork(JsonDoc::Parse(doc.dump(), file_));
    } catch (const InputError& e) {
      throw InputError(file_, At(line_of(e.field())), e.field(),
                       e.message() + " (in the route imported from this PCF)");
    }
    net.file = file_;
    net.format = "pcf";
    for (size_t i = 0; i < net.fittings.size(); ++i) {
      net.fittings[i].loc = At(lines[i]);
      net.fittings[i].toward_loc = net.fittings[i].branch_loc = net.fittings[i].flat_loc = At(lines[i]);
    }
    net.start_loc = At(out.start_line);
    std::vector<Warning> ws = warnings_;
    for (auto w : net.warnings) {
      w.file = file_;
      w.loc = At(line_of(w.field));
      ws.push_back(w);
    }
    net.warnings = ws;
    Route route(net);  // throws (located) on a route that runs into itself
    // How far the file's joints are from the route (drift from rounding, raised radii, ...).
    for (const auto& ex : expected_) {
      double d = DistanceToRoute(route, ex.file_point);
      if (d > out.max_deviation_mm) {
        out.max_deviation_mm = d;
        out.max_deviation_line = ex.line;
      }
    }
    if (out.max_deviation_mm > std::max(1.0, opt_.tolerance_mm))
      net.warnings.push_back({file_, At(out.max_deviation_line), "route",
                              "the route passes " + Num(out.max_deviation_mm, 2) +
                                  " mm from this end point of the file (the largest deviation; see the "
                                  "warnings above for why)"});
    out.network = std::move(net);
    return out;
  }

  static double DistanceToRoute(const Route& route, const Vec3& q) {
    double best = 1e300;
    for (const Segment& sg : route.segments()) {
      Vec3 c;
      if (sg.kind == Segment::Kind::kLine) {
        double t = std::clamp((q - sg.p0).dot(sg.dir), 0.0, sg.length);
        c = sg.p0 + t * sg.dir;
      } else {
        Vec3 v = q - sg.center;
        Vec3 vp = v - v.dot(sg.binormal) * sg.binormal;
        Vec3 r0 = -sg.normal0, t0 = sg.f0.t;
        double phi = std::atan2(vp.dot(t0), vp.dot(r0));
        phi = std::clamp(phi, 0.0, sg.angle_rad);
        c = sg.center + sg.radius * (std::cos(phi) * r0 + std::sin(phi) * t0);
      }
      best = std::min(best, (q - c).norm());
    }
    return best;
  }

  struct Expected {
    Vec3 route_point;
    Vec3 file_point;
    int line = 0;
  };

  std::string file_;
  PcfOptions opt_;
  Parsed parsed_;
  std::vector<Warning> warnings_;
  std::vector<int> selected_;
  std::string pipeline_name_;
  std::optional<Bores> bores_;
  Graph graph_;
  std::vector<std::pair<int, int>> open_nodes_;  // (component, port)
  std::vector<PcfEnd> ends_;
  std::vector<BranchChoice> branches_;
  double route_length_ = 0;
  std::vector<PcfRoute> candidates_;
  int off_groups_ = 0;
  std::map<int, std::vector<int>> olets_;
  std::set<int> olets_on_route_;
  // emission state
  Vec3 p_ = Vec3::Zero(), d_ = Vec3::UnitX(), start_ = Vec3::Zero(), start_dir_ = Vec3::UnitX();
  PipeSpec current_, first_pipe_;
  bool pending_ = false;
  PipeSpec pend_pipe_;
  double pend_len_ = 0;
  Vec3 pend_p0_ = Vec3::Zero();
  std::vector<int> pend_lines_;
  std::vector<Opening> pend_open_;
  std::vector<Emitted> fittings_;
  std::vector<Expected> expected_;
  bool end_closed_ = false;
};

}  // namespace

bool LooksLikePcf(std::string_view text) {
  static const std::string_view kKeys[] = {"ISOGEN-FILES", "UNITS-BORE", "UNITS-CO-ORDS",
                                           "PIPELINE-REFERENCE"};
  size_t pos = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;
  while (pos < text.size()) {
    size_t end = text.find_first_of("\r\n", pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    for (auto k : kKeys)
      if (line.substr(0, k.size()) == k &&
          (line.size() == k.size() || line[k.size()] == ' ' || line[k.size()] == '\t'))
        return true;
    pos = end + 1;
  }
  return false;
}

PcfImport ImportPcf(const std::string& text, const std::string& file, const PcfOptions& options) {
  Importer imp(file, options);
  return imp.Run(text);
}

}  // namespace pipeclimb::network
