// pipeclimb-network/1 JSON <-> NetworkSpec: the syntax, types and fields of the format. Values
// are checked by BuildNetwork (builder.cpp), for JSON and PCF alike.
#include <filesystem>
#include <ostream>

#include "core/json_reader.h"
#include "core/json_write.h"
#include "core/limits.h"
#include "network/spec.h"

namespace pipeclimb::network {
namespace {

using json = nlohmann::json;

class Reader {
 public:
  explicit Reader(const JsonDoc& doc) : r_(doc) {}

  Field At(const std::string& ptr) const { return {r_.Loc(ptr), FieldName(ptr)}; }
  Given<double> Num(const std::string& ptr) const { return {r_.Number(ptr), At(ptr)}; }
  Given<std::string> Str(const std::string& ptr) const { return {r_.String(ptr), At(ptr)}; }
  Given<Vec3> Dir(const std::string& ptr) const {
    return {r_.Direction(ptr, limits::kMaxCoordinateMm), At(ptr)};
  }
  std::optional<Given<double>> OptNum(const std::string& obj, const char* key) const {
    if (!r_.Has(obj, key)) return std::nullopt;
    return Num(obj + "/" + key);
  }

  PipeSpec Pipe(const std::string& ptr) const {
    r_.Object(ptr,
              "a pipe: {\"nps\": \"10\", \"schedule\": \"40\"}, {\"od_mm\": ..., \"wall_mm\": "
              "...} or {\"id_mm\": ...}");
    r_.AllowOnly(ptr, {"nps", "schedule", "od_mm", "wall_mm", "id_mm", "label"}, "a pipe");
    PipeSpec p;
    p.at = At(ptr);
    if (r_.Has(ptr, "label")) p.label = r_.String(ptr + "/label");
    const bool nps = r_.Has(ptr, "nps"), sched = r_.Has(ptr, "schedule"), od = r_.Has(ptr, "od_mm"),
               wall = r_.Has(ptr, "wall_mm"), id = r_.Has(ptr, "id_mm");
    if (nps) p.nps = Str(ptr + "/nps");
    if (sched) {
      if (!nps) r_.Fail(ptr + "/schedule", "a schedule needs an \"nps\" beside it");
      if (od || wall || id)
        r_.Fail(ptr,
                "give either nps + schedule or explicit dimensions (od_mm + wall_mm, or "
                "id_mm), not both");
      p.schedule = Str(ptr + "/schedule");
      return p;
    }
    if (od || wall) {
      if (!od) r_.Fail(ptr, "missing field \"od_mm\" (wall_mm needs od_mm)");
      if (!wall) r_.Fail(ptr, "missing field \"wall_mm\" (od_mm needs wall_mm)");
      if (id) r_.Fail(ptr + "/id_mm", "give od_mm + wall_mm or id_mm, not both");
      p.od_mm = Num(ptr + "/od_mm");
      p.wall_mm = Num(ptr + "/wall_mm");
      return p;
    }
    if (id) {
      p.id_mm = Num(ptr + "/id_mm");
      return p;
    }
    if (!nps)
      r_.Fail(ptr, "a pipe needs {\"nps\", \"schedule\"}, {\"od_mm\", \"wall_mm\"} or {\"id_mm\"}");
    return p;  // an nps alone: BuildNetwork says what is missing once the NPS is checked
  }

  FittingSpec Fitting(const std::string& ptr) const {
    r_.Object(ptr, "a fitting object with a \"type\"");
    r_.Require(ptr, "type", "every fitting");
    const std::string type =
        r_.Enum(ptr + "/type", {"pipe", "elbow", "bend", "reducer", "tee", "cap"});
    const std::string what = std::string(type == "elbow" ? "an " : "a ") + type;
    FittingSpec f;
    f.at = At(ptr);
    if (r_.Has(ptr, "source")) f.source = r_.String(ptr + "/source");
    auto read_pipe = [&] {
      if (r_.Has(ptr, "pipe")) f.pipe = Pipe(ptr + "/pipe");
    };
    auto toward = [&](const char* key) {
      r_.Require(ptr, key, what + ", the direction it turns to");
      return Dir(ptr + "/" + key);
    };
    if (type == "pipe") {
      r_.AllowOnly(ptr, {"type", "length_mm", "pipe", "source"}, what);
      read_pipe();
      r_.Require(ptr, "length_mm", what);
      f.kind = PipeFittingSpec{Num(ptr + "/length_mm")};
    } else if (type == "elbow") {
      r_.AllowOnly(ptr, {"type", "angle_deg", "radius", "radius_mm", "toward", "pipe", "source"},
                   what);
      read_pipe();
      ElbowSpec e;
      r_.Require(ptr, "angle_deg", what + " (45, 90 or 180)");
      e.angle_deg = Num(ptr + "/angle_deg");
      if (r_.Has(ptr, "radius") && r_.Has(ptr, "radius_mm"))
        r_.Fail(ptr + "/radius_mm", "give \"radius\" (long/short) or \"radius_mm\", not both");
      if (r_.Has(ptr, "radius"))
        e.radius =
            Given<std::string>{r_.Enum(ptr + "/radius", {"long", "short"}), At(ptr + "/radius")};
      e.radius_mm = OptNum(ptr, "radius_mm");
      e.toward = toward("toward");
      f.kind = e;
    } else if (type == "bend") {
      r_.AllowOnly(ptr, {"type", "angle_deg", "radius_d", "radius_mm", "toward", "pipe", "source"},
                   what);
      read_pipe();
      BendSpec b;
      r_.Require(ptr, "angle_deg", what);
      b.angle_deg = Num(ptr + "/angle_deg");
      const bool d = r_.Has(ptr, "radius_d"), mm = r_.Has(ptr, "radius_mm");
      if (d && mm) r_.Fail(ptr + "/radius_mm", "give \"radius_d\" or \"radius_mm\", not both");
      if (!d && !mm)
        r_.Fail(ptr, "missing field \"radius_d\" or \"radius_mm\" (required for a bend)");
      b.radius_d = OptNum(ptr, "radius_d");
      b.radius_mm = OptNum(ptr, "radius_mm");
      b.toward = toward("toward");
      f.kind = b;
    } else if (type == "reducer") {
      r_.AllowOnly(ptr, {"type", "kind", "to", "length_mm", "flat", "offset_mm", "pipe", "source"},
                   what);
      read_pipe();
      ReducerSpec rd;
      r_.Require(ptr, "kind", what + ": \"concentric\" or \"eccentric\"");
      rd.eccentric = r_.Enum(ptr + "/kind", {"concentric", "eccentric"}) == "eccentric";
      r_.Require(ptr, "to", what + ": the pipe after it");
      rd.to = Pipe(ptr + "/to");
      rd.length_mm = OptNum(ptr, "length_mm");
      if (rd.eccentric) {
        r_.Require(ptr, "flat", "an eccentric reducer: the side kept in line, e.g. \"-z\"");
        rd.flat = Dir(ptr + "/flat");
        rd.offset_mm = OptNum(ptr, "offset_mm");
      } else if (r_.Has(ptr, "flat")) {
        r_.Fail(ptr + "/flat", "\"flat\" applies only to an eccentric reducer");
      } else if (r_.Has(ptr, "offset_mm")) {
        r_.Fail(ptr + "/offset_mm", "\"offset_mm\" applies only to an eccentric reducer");
      }
      f.kind = rd;
    } else if (type == "tee") {
      r_.AllowOnly(ptr,
                   {"type", "branch_toward", "branch", "follow", "center_to_end_mm", "outlet_mm",
                    "pipe", "source"},
                   what);
      read_pipe();
      TeeSpec t;
      r_.Require(ptr, "branch_toward", what + ": the direction of the branch");
      t.branch_toward = Dir(ptr + "/branch_toward");
      if (r_.Has(ptr, "branch")) t.branch = Pipe(ptr + "/branch");
      t.follow_branch =
          r_.Has(ptr, "follow") && r_.Enum(ptr + "/follow", {"run", "branch"}) == "branch";
      t.center_to_end_mm = OptNum(ptr, "center_to_end_mm");
      t.outlet_mm = OptNum(ptr, "outlet_mm");
      f.kind = t;
    } else {
      r_.AllowOnly(ptr, {"type", "length_mm", "pipe", "source"}, what);
      read_pipe();
      f.kind = CapSpec{OptNum(ptr, "length_mm")};
    }
    return f;
  }

  NetworkSpec Network() const {
    NetworkSpec n;
    n.file = r_.file();
    r_.Object("", "a pipeclimb-network/1 object");
    r_.AllowOnly("", {"format", "name", "description", "pipe", "start", "route"},
                 "a pipeclimb-network/1 file");
    r_.Require("", "format", "a network file (\"pipeclimb-network/1\")");
    const std::string format = r_.String("/format");
    if (format != "pipeclimb-network/1")
      r_.Fail("/format", "\"" + format + "\" is not supported (allowed: \"pipeclimb-network/1\")");
    n.name =
        r_.Has("", "name") ? r_.String("/name") : std::filesystem::path(n.file).stem().string();
    if (r_.Has("", "description")) n.description = r_.String("/description");
    r_.Require("", "pipe", "a network (the route's default pipe)");
    n.pipe = Pipe("/pipe");
    r_.Require("", "start", "a network (start point and direction)");
    r_.Object("/start", "{\"point_mm\": [x, y, z], \"direction\": [x, y, z]}");
    r_.AllowOnly("/start", {"point_mm", "direction", "up"}, "start");
    r_.Require("/start", "point_mm", "start");
    r_.Require("/start", "direction", "start");
    n.start_at = At("/start");
    n.start_point = {r_.Vector("/start/point_mm", /*allow_zero=*/true, limits::kMaxCoordinateMm),
                     At("/start/point_mm")};
    n.start_direction = Dir("/start/direction");
    if (r_.Has("/start", "up")) n.start_up = Dir("/start/up");
    r_.Require("", "route", "a network (the list of fittings)");
    const json& route = r_.At("/route");
    if (!route.is_array())
      r_.Fail("/route", JsonReader::Shown(route) + " is " + JsonReader::TypeName(route) +
                            "; expected an array of fittings");
    if (route.empty()) r_.Fail("/route", "is empty (a route needs at least one fitting)");
    if (route.size() > static_cast<size_t>(limits::kMaxFittings))
      r_.Fail("/route", "has " + std::to_string(route.size()) + " fittings (allowed: at most " +
                            std::to_string(limits::kMaxFittings) + ")");
    n.route.reserve(route.size());
    for (size_t i = 0; i < route.size(); ++i)
      n.route.push_back(Fitting("/route/" + std::to_string(i)));
    return n;
  }

 private:
  JsonReader r_;
};

void WritePipe(JsonWriter& w, const PipeSpec& p) {
  w.BeginObject(/*ordered=*/true);
  if (p.nps) w.Field("nps", p.nps->value);
  if (p.schedule) w.Field("schedule", p.schedule->value);
  if (p.od_mm) w.Field("od_mm", p.od_mm->value);
  if (p.wall_mm) w.Field("wall_mm", p.wall_mm->value);
  if (p.id_mm) w.Field("id_mm", p.id_mm->value);
  if (!p.label.empty()) w.Field("label", p.label);
  w.EndObject();
}

void WriteVec(JsonWriter& w, const char* key, const Vec3& v) { w.Vec3(key, v.x(), v.y(), v.z()); }

void WriteFitting(JsonWriter& w, const FittingSpec& f) {
  w.BeginObject(/*ordered=*/true);
  std::visit(
      [&](const auto& k) {
        using K = std::decay_t<decltype(k)>;
        if constexpr (std::is_same_v<K, PipeFittingSpec>) {
          w.Field("type", "pipe").Field("length_mm", k.length_mm.value);
        } else if constexpr (std::is_same_v<K, ElbowSpec>) {
          w.Field("type", "elbow").Field("angle_deg", k.angle_deg.value);
          if (k.radius) w.Field("radius", k.radius->value);
          if (k.radius_mm) w.Field("radius_mm", k.radius_mm->value);
          WriteVec(w, "toward", k.toward.value);
        } else if constexpr (std::is_same_v<K, BendSpec>) {
          w.Field("type", "bend").Field("angle_deg", k.angle_deg.value);
          if (k.radius_d) w.Field("radius_d", k.radius_d->value);
          if (k.radius_mm) w.Field("radius_mm", k.radius_mm->value);
          WriteVec(w, "toward", k.toward.value);
        } else if constexpr (std::is_same_v<K, ReducerSpec>) {
          w.Field("type", "reducer").Key("to");
          WritePipe(w, k.to);
          if (k.length_mm) w.Field("length_mm", k.length_mm->value);
          w.Field("kind", k.eccentric ? "eccentric" : "concentric");
          if (k.flat) WriteVec(w, "flat", k.flat->value);
          if (k.offset_mm) w.Field("offset_mm", k.offset_mm->value);
        } else if constexpr (std::is_same_v<K, TeeSpec>) {
          w.Field("type", "tee");
          WriteVec(w, "branch_toward", k.branch_toward.value);
          if (k.branch) {
            w.Key("branch");
            WritePipe(w, *k.branch);
          }
          if (k.center_to_end_mm) w.Field("center_to_end_mm", k.center_to_end_mm->value);
          if (k.outlet_mm) w.Field("outlet_mm", k.outlet_mm->value);
          w.Field("follow", k.follow_branch ? "branch" : "run");
        } else {
          w.Field("type", "cap");
          if (k.length_mm) w.Field("length_mm", k.length_mm->value);
        }
      },
      f.kind);
  if (f.pipe) {
    w.Key("pipe");
    WritePipe(w, *f.pipe);
  }
  if (!f.source.empty()) w.Field("source", f.source);
  w.EndObject();
}

}  // namespace

NetworkSpec ReadNetworkSpec(const std::string& text, const std::string& file) {
  const JsonDoc doc = JsonDoc::Parse(text, file);
  return Reader(doc).Network();
}

Network ReadNetwork(const std::string& text, const std::string& file) {
  return BuildNetwork(ReadNetworkSpec(text, file));
}

void WriteNetworkJson(std::ostream& os, const NetworkSpec& n) {
  JsonWriter w(os);
  w.BeginObject(/*ordered=*/true);
  w.Field("format", "pipeclimb-network/1")
      .Field("name", n.name)
      .Field("description", n.description);
  w.Key("pipe");
  WritePipe(w, n.pipe);
  w.Key("start").BeginObject(/*ordered=*/true);
  WriteVec(w, "point_mm", n.start_point.value);
  WriteVec(w, "direction", n.start_direction.value);
  if (n.start_up) WriteVec(w, "up", n.start_up->value);
  w.EndObject();
  w.Key("route").BeginArray();
  for (const auto& f : n.route) WriteFitting(w, f);
  w.EndArray();
  w.EndObject();
}

}  // namespace pipeclimb::network
