#include "network/network.h"

#include "core/limits.h"
#include "network/json_reader.h"
#include "network/pcf.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace pipeclimb::network {
namespace {

using json = nlohmann::json;
using Reader = JsonReader;
using reader_detail::Fmt;
using reader_detail::Display;
using reader_detail::Shown;
using reader_detail::TypeName;

std::string WithStatus(const standards::FittingDim& d) {
  return std::string(standards::ToString(d.status));
}

Pipe ReadPipe(const Reader& r, const std::string& ptr) {
  r.Object(ptr, "a pipe: {\"nps\": \"10\", \"schedule\": \"40\"}, {\"od_mm\": ..., \"wall_mm\": "
                "...} or {\"id_mm\": ...}");
  r.AllowOnly(ptr, {"nps", "schedule", "od_mm", "wall_mm", "id_mm", "label"}, "a pipe");
  Pipe p;
  if (r.Has(ptr, "label")) p.label = r.String(ptr + "/label");
  const bool nps = r.Has(ptr, "nps"), sched = r.Has(ptr, "schedule"), od = r.Has(ptr, "od_mm"),
             wall = r.Has(ptr, "wall_mm"), id = r.Has(ptr, "id_mm");
  if (nps) {
    p.nps = r.String(ptr + "/nps");
    try {
      standards::NominalInches(p.nps);
    } catch (const standards::StandardsError& e) {
      r.Fail(ptr + "/nps", e.what());
    }
  }
  if (sched) {
    if (!nps) r.Fail(ptr + "/schedule", "a schedule needs an \"nps\" beside it");
    if (od || wall || id)
      r.Fail(ptr, "give either nps + schedule or explicit dimensions (od_mm + wall_mm, or "
                  "id_mm), not both");
    p.schedule = r.String(ptr + "/schedule");
    standards::PipeSize size;
    try {
      size = standards::LookupPipe(p.nps, p.schedule);
    } catch (const standards::StandardsError& e) {
      // An unknown NPS is the NPS's fault; an unknown schedule is the schedule's.
      bool nps_known = !standards::SchedulesFor(p.nps).empty();
      r.Fail(ptr + (nps_known ? "/schedule" : "/nps"), e.what());
    }
    p.schedule = size.schedule;
    p.od_mm = size.od_mm;
    p.wall_mm = size.wall_mm;
    p.id_mm = size.id_mm;
    if (p.wall_mm <= 0)
      r.Fail(ptr + "/schedule", "the tables list NPS " + p.nps + " Sch " + p.schedule +
                                    " without a metric wall (status " +
                                    std::string(standards::ToString(size.status)) +
                                    "); give od_mm and wall_mm explicitly");
    p.source = "ASME " + size.standard + " NPS " + p.nps + " Sch " + p.schedule + " (" +
               std::string(standards::ToString(size.status)) + ")";
    return p;
  }
  if (nps && standards::SchedulesFor(p.nps).empty()) {
    try {
      standards::LookupPipe(p.nps, "40");
    } catch (const standards::StandardsError& e) {
      r.Fail(ptr + "/nps", e.what());
    }
  }
  if (od || wall) {
    if (!od) r.Fail(ptr, "missing field \"od_mm\" (wall_mm needs od_mm)");
    if (!wall) r.Fail(ptr, "missing field \"wall_mm\" (od_mm needs wall_mm)");
    if (id) r.Fail(ptr + "/id_mm", "give od_mm + wall_mm or id_mm, not both");
    p.od_mm = r.Length(ptr + "/od_mm", kMaxDiameterMm, kMinDiameterMm);
    p.wall_mm = r.Length(ptr + "/wall_mm", kMaxDiameterMm, kMinWallMm);
    if (2 * p.wall_mm >= p.od_mm)
      r.Fail(ptr + "/wall_mm", Fmt(p.wall_mm) + " leaves no bore in od_mm " + Fmt(p.od_mm) +
                                   " (allowed: less than od_mm / 2 = " + Fmt(p.od_mm / 2) + ")");
    p.id_mm = p.od_mm - 2 * p.wall_mm;
    p.source = "explicit od_mm/wall_mm";
    return p;
  }
  if (id) {
    p.id_mm = r.Length(ptr + "/id_mm", kMaxDiameterMm, kMinDiameterMm);
    p.source = "explicit id_mm";
    return p;
  }
  if (nps) r.Fail(ptr, "missing field \"schedule\" (an nps needs a schedule, e.g. \"40\")");
  r.Fail(ptr, "a pipe needs {\"nps\", \"schedule\"}, {\"od_mm\", \"wall_mm\"} or {\"id_mm\"}");
}

// B16.9 dimension for the fitting's NPS, or a located error saying how to give it explicitly.
standards::FittingDim Table(const Reader& r, const std::string& ptr, const Pipe& pipe,
                            const char* fitting, const char* dim, const std::string& alt) {
  if (pipe.nps.empty())
    r.Fail(ptr, "the pipe has no NPS, so the ASME B16.9 " + std::string(fitting) + " " + dim +
                    " is unknown; give " + alt);
  try {
    return standards::LookupFitting(pipe.nps, fitting, dim);
  } catch (const standards::StandardsError& e) {
    r.Fail(ptr, std::string(e.what()) + " (as " + alt + ")");
  }
}

void AddTableDim(Fitting& f, const std::string& name, const standards::FittingDim& d,
                 double used_mm, const std::string& how = "") {
  DimensionUsed u;
  u.name = name;
  u.mm = used_mm;
  u.source = "B16.9 " + d.fitting + " " + d.dimension + " = " + Fmt(d.mm) + " mm" +
             (how.empty() ? "" : " " + how);
  u.status = WithStatus(d);
  u.note = d.note;
  if (!d.disagreeing.empty()) u.note += (u.note.empty() ? "" : "; ") + ("disagreeing: " + d.disagreeing);
  f.dims.push_back(u);
}

void AddGivenDim(Fitting& f, const std::string& name, double mm) {
  f.dims.push_back({name, mm, "file", "given", ""});
}

void ReadFitting(const Reader& r, const std::string& ptr, Fitting& f, const Pipe& current,
                 std::vector<Warning>& warnings) {
  r.Object(ptr, "a fitting object with a \"type\"");
  r.Require(ptr, "type", "every fitting");
  std::string type =
      r.Enum(ptr + "/type", {"pipe", "elbow", "bend", "reducer", "tee", "cap"});
  f.loc = r.Loc(ptr);
  if (r.Has(ptr, "source")) f.source = r.String(ptr + "/source");
  f.pipe = r.Has(ptr, "pipe") ? ReadPipe(r, ptr + "/pipe") : current;
  f.pipe_out = f.pipe;
  const std::string what = std::string(type == "elbow" ? "an " : "a ") + type;
  const double bore_r = f.pipe.bore_radius_mm();

  auto read_toward = [&](const char* key) {
    r.Require(ptr, key, what + ", the direction it turns to");
    f.toward = r.Direction(ptr + "/" + key);
    f.toward_loc = r.Loc(ptr + "/" + key);
  };
  auto check_radius = [&](const std::string& field) {
    if (f.radius_mm <= bore_r)
      r.Fail(ptr + field, Fmt(f.radius_mm) + " mm is not larger than the bore radius " +
                              Fmt(bore_r) + " mm (allowed: radius > bore radius)");
  };

  if (type == "pipe") {
    f.type = FittingType::kPipe;
    r.AllowOnly(ptr, {"type", "length_mm", "pipe", "source"}, what);
    r.Require(ptr, "length_mm", what);
    f.length_mm = r.Length(ptr + "/length_mm");
    AddGivenDim(f, "length", f.length_mm);
  } else if (type == "elbow") {
    f.type = FittingType::kElbow;
    r.AllowOnly(ptr, {"type", "angle_deg", "radius", "radius_mm", "toward", "pipe", "source"}, what);
    r.Require(ptr, "angle_deg", what + " (45, 90 or 180)");
    f.angle_deg = r.Number(ptr + "/angle_deg");
    if (f.angle_deg != 45 && f.angle_deg != 90 && f.angle_deg != 180)
      r.Fail(ptr + "/angle_deg", Fmt(f.angle_deg) +
                                     " is not a B16.9 elbow angle (allowed: 45, 90, 180; use a "
                                     "\"bend\" for other angles)");
    if (r.Has(ptr, "radius") && r.Has(ptr, "radius_mm"))
      r.Fail(ptr + "/radius_mm", "give \"radius\" (long/short) or \"radius_mm\", not both");
    if (r.Has(ptr, "radius_mm")) {
      f.radius_mm = r.Length(ptr + "/radius_mm");
      f.radius_kind = "radius_mm";
      AddGivenDim(f, "R", f.radius_mm);
      check_radius("/radius_mm");
    } else {
      f.radius_kind = r.Has(ptr, "radius") ? r.Enum(ptr + "/radius", {"long", "short"}) : "long";
      const bool lr = f.radius_kind == "long";
      const std::string field = r.Has(ptr, "radius") ? "/radius" : "";
      const std::string alt = "\"radius_mm\"";
      if (f.angle_deg == 180) {
        auto o = Table(r, ptr + field, f.pipe, lr ? "return180_lr" : "return180_sr", "O", alt);
        f.radius_mm = o.mm / 2;
        AddTableDim(f, "R", o, f.radius_mm, "(R = O/2)");
      } else {
        auto a = Table(r, ptr + field, f.pipe, lr ? "elbow90_lr" : "elbow90_sr", "A", alt);
        f.radius_mm = a.mm;
        AddTableDim(f, "R", a, f.radius_mm, f.angle_deg == 45 ? "(R of the 90° elbow)" : "(R = A)");
        if (f.angle_deg == 45 && lr) {
          if (auto b = standards::FindFitting(f.pipe.nps, "elbow45_lr", "B")) {
            double b_calc = f.radius_mm * std::tan(M_PI / 8);
            AddTableDim(f, "B", *b, b->mm,
                        "(table; R tan 22.5° = " + Fmt(std::round(b_calc * 10) / 10) + " mm)");
          }
        }
      }
      check_radius(field);
    }
    read_toward("toward");
  } else if (type == "bend") {
    f.type = FittingType::kBend;
    r.AllowOnly(ptr, {"type", "angle_deg", "radius_d", "radius_mm", "toward", "pipe", "source"}, what);
    r.Require(ptr, "angle_deg", what);
    f.angle_deg = r.Number(ptr + "/angle_deg");
    if (!(f.angle_deg >= kMinBendDeg) || f.angle_deg > 180)
      r.Fail(ptr + "/angle_deg", Fmt(f.angle_deg) + " is outside the allowed range [" +
                                     Fmt(kMinBendDeg) + ", 180] degrees");
    const bool d = r.Has(ptr, "radius_d"), mm = r.Has(ptr, "radius_mm");
    if (d && mm) r.Fail(ptr + "/radius_mm", "give \"radius_d\" or \"radius_mm\", not both");
    if (!d && !mm) r.Fail(ptr, "missing field \"radius_d\" or \"radius_mm\" (required for a bend)");
    if (mm) {
      f.radius_mm = r.Length(ptr + "/radius_mm");
      f.radius_kind = "radius_mm";
      AddGivenDim(f, "R", f.radius_mm);
      check_radius("/radius_mm");
    } else {
      double k = r.Number(ptr + "/radius_d");
      if (!(k > 0) || k > 100)
        r.Fail(ptr + "/radius_d", Fmt(k) + " is outside the allowed range (0, 100] diameters");
      if (f.pipe.nps.empty())
        r.Fail(ptr + "/radius_d",
               "radius_d needs a pipe with an NPS (R = radius_d x NPS x 25.4 mm); give radius_mm");
      f.radius_mm = k * standards::NominalInches(f.pipe.nps) * 25.4;
      f.radius_kind = "radius_d";
      f.dims.push_back({"R", f.radius_mm, Fmt(k) + "D, D = NPS " + f.pipe.nps + " x 25.4 mm",
                        "given", ""});
      check_radius("/radius_d");
    }
    read_toward("toward");
  } else if (type == "reducer") {
    f.type = FittingType::kReducer;
    r.AllowOnly(ptr, {"type", "kind", "to", "length_mm", "flat", "offset_mm", "pipe", "source"}, what);
    r.Require(ptr, "kind", what + ": \"concentric\" or \"eccentric\"");
    f.eccentric = r.Enum(ptr + "/kind", {"concentric", "eccentric"}) == "eccentric";
    r.Require(ptr, "to", what + ": the pipe after it");
    f.pipe_out = ReadPipe(r, ptr + "/to");
    if (std::abs(f.pipe_out.id_mm - f.pipe.id_mm) < 1e-9)
      r.Fail(ptr + "/to", "the pipe after the reducer has the same bore (" + Fmt(f.pipe.id_mm) +
                              " mm) as the pipe before it");
    if (r.Has(ptr, "length_mm")) {
      f.length_mm = r.Length(ptr + "/length_mm");
      AddGivenDim(f, "H", f.length_mm);
    } else if (!f.pipe.nps.empty() && f.pipe.nps == f.pipe_out.nps) {
      r.Fail(ptr, "B16.9 has no reducer between two walls of NPS " + f.pipe.nps +
                      " (its H is for a change of size); give \"length_mm\"");
    } else {
      // B16.9 lists H by the large end.
      const Pipe& large = f.pipe.id_mm >= f.pipe_out.id_mm ? f.pipe : f.pipe_out;
      auto h = Table(r, ptr, large, "reducer", "H", "\"length_mm\"");
      f.length_mm = h.mm;
      AddTableDim(f, "H", h, h.mm);
    }
    if (f.eccentric) {
      r.Require(ptr, "flat", "an eccentric reducer: the side kept in line, e.g. \"-z\"");
      f.flat = r.Direction(ptr + "/flat");
      f.flat_loc = r.Loc(ptr + "/flat");
      if (r.Has(ptr, "offset_mm")) {
        const double o = r.Number(ptr + "/offset_mm");
        const double lim = std::max(f.pipe.bore_radius_mm(), f.pipe_out.bore_radius_mm());
        if (!(o >= 0) || o > lim)
          r.Fail(ptr + "/offset_mm", Fmt(o) + " is outside the allowed range [0, " + Fmt(lim) +
                                         "] mm (at most the larger bore radius)");
        f.offset_mm = o;
      }
    } else if (r.Has(ptr, "flat")) {
      r.Fail(ptr + "/flat", "\"flat\" applies only to an eccentric reducer");
    } else if (r.Has(ptr, "offset_mm")) {
      r.Fail(ptr + "/offset_mm", "\"offset_mm\" applies only to an eccentric reducer");
    }
  } else if (type == "tee") {
    f.type = FittingType::kTee;
    r.AllowOnly(ptr, {"type", "branch_toward", "branch", "follow", "center_to_end_mm",
                      "outlet_mm", "pipe", "source"},
                what);
    r.Require(ptr, "branch_toward", what + ": the direction of the branch");
    f.branch_toward = r.Direction(ptr + "/branch_toward");
    f.branch_loc = r.Loc(ptr + "/branch_toward");
    f.branch = r.Has(ptr, "branch") ? ReadPipe(r, ptr + "/branch") : f.pipe;
    if (f.branch.id_mm > f.pipe.id_mm + 1e-9)
      r.Fail(ptr + "/branch", "branch bore " + Fmt(f.branch.id_mm) +
                                  " mm is larger than the run bore " + Fmt(f.pipe.id_mm) +
                                  " mm (allowed: at most the run's)");
    f.follow_branch =
        r.Has(ptr, "follow") && r.Enum(ptr + "/follow", {"run", "branch"}) == "branch";
    if (r.Has(ptr, "center_to_end_mm")) {
      f.length_mm = r.Length(ptr + "/center_to_end_mm");
      AddGivenDim(f, "C", f.length_mm);
    } else {
      auto c = Table(r, ptr, f.pipe, "tee", "C", "\"center_to_end_mm\" and \"outlet_mm\"");
      f.length_mm = c.mm;
      AddTableDim(f, "C", c, c.mm);
    }
    if (r.Has(ptr, "outlet_mm")) {
      f.outlet_mm = r.Length(ptr + "/outlet_mm");
      AddGivenDim(f, "M", f.outlet_mm);
    } else {
      auto m = Table(r, ptr, f.pipe, "tee", "M", "\"center_to_end_mm\" and \"outlet_mm\"");
      f.outlet_mm = m.mm;
      AddTableDim(f, "M", m, m.mm);
      if (f.branch.id_mm < f.pipe.id_mm - 1e-9)
        warnings.push_back({r.file(), f.loc, Display(ptr),
                            "reducing-tee outlet M is not in the B16.9 tables; used the straight "
                            "tee's M = " + Fmt(m.mm) + " mm (give outlet_mm to override)"});
    }
    if (f.length_mm < f.branch.bore_radius_mm())
      r.Fail(ptr + (r.Has(ptr, "center_to_end_mm") ? "/center_to_end_mm" : ""),
             "centre-to-end " + Fmt(f.length_mm) + " mm is shorter than the branch bore radius " +
                 Fmt(f.branch.bore_radius_mm()) + " mm");
    if (f.outlet_mm < f.pipe.bore_radius_mm())
      r.Fail(ptr + (r.Has(ptr, "outlet_mm") ? "/outlet_mm" : ""),
             "outlet " + Fmt(f.outlet_mm) + " mm is shorter than the run bore radius " +
                 Fmt(f.pipe.bore_radius_mm()) + " mm");
    f.pipe_out = f.follow_branch ? f.branch : f.pipe;
  } else {  // cap
    f.type = FittingType::kCap;
    r.AllowOnly(ptr, {"type", "length_mm", "pipe", "source"}, what);
    if (r.Has(ptr, "length_mm")) {
      f.length_mm = r.Length(ptr + "/length_mm");
      AddGivenDim(f, "E", f.length_mm);
    } else {
      auto e = Table(r, ptr, f.pipe, "cap", "E", "\"length_mm\"");
      f.length_mm = e.mm;
      AddTableDim(f, "E", e, e.mm);
    }
    if (f.length_mm < 0.5 * bore_r)
      r.Fail(ptr + (r.Has(ptr, "length_mm") ? "/length_mm" : ""),
             Fmt(f.length_mm) + " mm is shorter than the cap's dished head (bore radius / 2 = " +
                 Fmt(0.5 * bore_r) + " mm)");
  }
}

}  // namespace

std::string Pipe::Describe() const {
  std::ostringstream os;
  if (!label.empty()) return label;
  if (!nps.empty() && !schedule.empty()) {
    os << "NPS " << nps << " Sch " << schedule;
  } else if (od_mm > 0) {
    os << "OD " << Fmt(od_mm) << " x " << Fmt(wall_mm) << " mm";
  } else {
    os << "ID " << Fmt(id_mm) << " mm";
  }
  return os.str();
}

std::string_view ToString(FittingType t) {
  switch (t) {
    case FittingType::kPipe: return "pipe";
    case FittingType::kElbow: return "elbow";
    case FittingType::kBend: return "bend";
    case FittingType::kReducer: return "reducer";
    case FittingType::kTee: return "tee";
    case FittingType::kCap: return "cap";
  }
  return "?";
}

std::string Fitting::Describe() const {
  std::ostringstream os;
  switch (type) {
    case FittingType::kPipe: os << "pipe"; break;
    case FittingType::kElbow:
      os << Fmt(angle_deg) << "° "
         << (radius_kind == "long" ? "LR " : radius_kind == "short" ? "SR " : "")
         << (angle_deg == 180 ? "return" : "elbow");
      break;
    case FittingType::kBend: os << Fmt(angle_deg) << "° bend"; break;
    case FittingType::kReducer:
      os << (eccentric ? "eccentric" : "concentric") << " reducer to " << pipe_out.Describe();
      break;
    case FittingType::kTee:
      if (branch.id_mm < pipe.id_mm)
        os << "reducing tee, branch " << branch.Describe();
      else
        os << "tee";
      os << (follow_branch ? " (into branch)" : " (run)");
      break;
    case FittingType::kCap: os << "cap"; break;
  }
  return os.str();
}

Network ReadNetwork(const JsonDoc& doc) {
  Reader r(doc);
  Network net;
  net.file = doc.file();
  r.Object("", "a pipeclimb-network/1 object");
  r.AllowOnly("", {"format", "name", "description", "pipe", "start", "route"},
              "a pipeclimb-network/1 file");
  r.Require("", "format", "a network file (\"pipeclimb-network/1\")");
  std::string format = r.String("/format");
  if (format != "pipeclimb-network/1")
    r.Fail("/format", "\"" + format + "\" is not supported (allowed: \"pipeclimb-network/1\")");
  net.name = r.Has("", "name") ? r.String("/name")
                               : std::filesystem::path(doc.file()).stem().string();
  if (r.Has("", "description")) net.description = r.String("/description");
  r.Require("", "pipe", "a network (the route's default pipe)");
  net.pipe = ReadPipe(r, "/pipe");

  r.Require("", "start", "a network (start point and direction)");
  r.Object("/start", "{\"point_mm\": [x, y, z], \"direction\": [x, y, z]}");
  r.AllowOnly("/start", {"point_mm", "direction", "up"}, "start");
  r.Require("/start", "point_mm", "start");
  r.Require("/start", "direction", "start");
  net.start_point = r.Vec3Of("/start/point_mm", /*allow_zero=*/true);
  net.start_direction = r.Direction("/start/direction").normalized();
  net.start_loc = r.Loc("/start");
  if (r.Has("/start", "up")) {
    Vec3 up = r.Direction("/start/up");
    if (up.normalized().cross(net.start_direction).norm() < 1e-6)
      r.Fail("/start/up", "is parallel to start.direction; give a direction across the pipe");
    net.start_up = up;
  }

  r.Require("", "route", "a network (the list of fittings)");
  const json& route = r.At("/route");
  if (!route.is_array()) r.Fail("/route", Shown(route) + " is " + TypeName(route) + "; expected an array of fittings");
  if (route.empty()) r.Fail("/route", "is empty (a route needs at least one fitting)");
  if (route.size() > static_cast<size_t>(limits::kMaxFittings))
    r.Fail("/route", "has " + std::to_string(route.size()) + " fittings (allowed: at most " +
                         std::to_string(limits::kMaxFittings) + ")");
  Pipe current = net.pipe;
  for (size_t i = 0; i < route.size(); ++i) {
    const std::string ptr = "/route/" + std::to_string(i);
    Fitting f;
    f.index = static_cast<int>(i);
    ReadFitting(r, ptr, f, current, net.warnings);
    if (!net.fittings.empty()) {
      const Fitting& prev = net.fittings.back();
      if (prev.type == FittingType::kCap)
        r.Fail(ptr, "follows a cap at route[" + std::to_string(prev.index) +
                        "] (a cap ends the route)");
      if (std::abs(prev.pipe_out.id_mm - f.pipe.id_mm) > 1e-6)
        net.warnings.push_back({doc.file(), f.loc, Display(ptr),
                                "bore steps from " + Fmt(prev.pipe_out.id_mm) + " to " +
                                    Fmt(f.pipe.id_mm) + " mm without a reducer"});
    }
    for (const auto& d : f.dims)
      if (d.status == "conflict" || d.status == "single_unverified")
        net.warnings.push_back({doc.file(), f.loc, Display(ptr),
                                "uses a disputed B16.9 row: " + d.source + " (" + d.status +
                                    (d.note.empty() ? "" : "; " + d.note) + ")"});
    if (f.type == FittingType::kReducer) current = f.pipe_out;
    if (f.type == FittingType::kTee && f.follow_branch) current = f.branch;
    net.fittings.push_back(std::move(f));
  }
  return net;
}

Network LoadNetwork(const std::string& path) {
  const std::string text = ReadTextFile(path);
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // PCF by content; a .pcf that is not a piping file gets the PCF reader's "not a PCF" error.
  if (LooksLikePcf(text) || ext == ".pcf") return ImportPcf(text, path, PcfOptions{}).network;
  return ReadNetwork(JsonDoc::Parse(text, path));
}

}  // namespace pipeclimb::network
