// pipeclimb-info/1: the fittings with their dimensions and sources, spans, end points and
// directions, bores, the centreline length, the bore's bounding box, the roll reference, warnings.
#include <ostream>

#include "core/format.h"
#include "core/table.h"
#include "records/records.h"

namespace pipeclimb::records {
namespace {

using format::Fixed;
using format::Round;

void VecField(JsonWriter& w, const char* key, const network::Vec3& v, int d) {
  w.Vec3(key, Round(v.x(), d), Round(v.y(), d), Round(v.z(), d));
}

std::string Dims(const network::Fitting& f) {
  std::string s;
  for (const auto& d : f.dims) {
    if (!s.empty()) s += "; ";
    s += d.name + " " + Fixed(d.mm, 1) + " (" +
         (d.status == "given" ? d.source : d.source + ", " + d.status) + ")";
  }
  return s;
}

}  // namespace

void WriteInfoJson(JsonWriter& w, const network::Route& route) {
  const network::Network& net = route.network();
  const auto [lo, hi] = route.Bounds();
  w.BeginObject();
  w.Key("bounds_mm").BeginObject();
  VecField(w, "max", hi, 3);
  VecField(w, "min", lo, 3);
  w.EndObject();
  w.Field("centerline_length_mm", Round(route.length(), 3));
  w.Field("description", net.description).Field("file", net.file);
  w.Key("fittings").BeginArray();
  for (const auto& g : route.fittings()) {
    const network::Fitting& f = net.fittings[g.index];
    const network::Joint& in = route.joints()[g.index];
    const network::Joint& out = route.joints()[g.index + 1];
    const network::Arc* arc = f.arc();
    const network::Tee* tee = f.get<network::Tee>();
    w.BeginObject();
    if (arc) w.Field("angle_deg", arc->angle_deg);
    w.Field("bore_radius_in_mm", Round(in.bore_radius, 3));
    w.Field("bore_radius_out_mm", Round(out.bore_radius, 3));
    if (tee) {
      w.Field("branch_bore_radius_mm", Round(tee->branch.bore_radius_mm(), 3));
      VecField(w, "branch_direction", g.branch_dir, 6);
    }
    w.Field("description", f.Describe());
    w.Key("dimensions").BeginArray();
    for (const auto& d : f.dims)
      w.BeginObject()
          .Field("mm", Round(d.mm, 3))
          .Field("name", d.name)
          .Field("note", d.note)
          .Field("source", d.source)
          .Field("status", d.status)
          .EndObject();
    w.EndArray();
    VecField(w, "end_direction", out.f.t, 6);
    VecField(w, "end_point_mm", out.p, 3);
    if (tee) w.Field("follow", tee->follow_branch ? "branch" : "run");
    w.Field("index", f.index)
        .Field("length_mm", Round(g.s1 - g.s0, 3))
        .Field("pipe", f.pipe.Describe());
    if (arc) w.Field("radius_mm", Round(arc->radius_mm, 3));
    w.Field("s_end_mm", Round(g.s1, 3)).Field("s_start_mm", Round(g.s0, 3));
    VecField(w, "start_direction", in.f.t, 6);
    VecField(w, "start_point_mm", in.p, 3);
    w.Field("type", network::ToString(f.type()));
    w.EndObject();
  }
  w.EndArray();
  w.Field("format", "pipeclimb-info/1")
      .Field("mu_reference", route.mu_reference())
      .Field("name", net.name);
  w.Key("pipe")
      .BeginObject()
      .Field("description", net.pipe.Describe())
      .Field("id_mm", Round(net.pipe.id_mm, 3))
      .Field("nps", net.pipe.nps)
      .Field("od_mm", Round(net.pipe.od_mm, 3))
      .Field("schedule", net.pipe.schedule)
      .Field("source", net.pipe.source)
      .Field("wall_mm", Round(net.pipe.wall_mm, 3))
      .EndObject();
  w.Key("warnings").BeginArray();
  for (const auto& warning : net.warnings) w.Value(warning.ToString());
  w.EndArray();
  w.EndObject();
}

void WriteInfoText(std::ostream& os, const network::Route& route) {
  const network::Network& net = route.network();
  os << net.name << "  (" << net.file << ")\n";
  if (!net.description.empty()) os << net.description << "\n";
  os << "pipe: " << net.pipe.Describe() << "  [" << net.pipe.source << "]  ID "
     << Fixed(net.pipe.id_mm, 2) << " mm";
  if (net.pipe.od_mm > 0)
    os << ", OD " << Fixed(net.pipe.od_mm, 2) << " mm, wall " << Fixed(net.pipe.wall_mm, 2)
       << " mm";
  os << "\n\n";
  TextTable t({"#", "fitting", "dimensions used (source, status)", "length mm", "s in..out mm",
               "start point mm", "end point mm", "end dir", "bore r in/out mm"});
  for (const auto& g : route.fittings()) {
    const network::Fitting& f = net.fittings[g.index];
    const network::Joint& in = route.joints()[g.index];
    const network::Joint& out = route.joints()[g.index + 1];
    t.Add({std::to_string(f.index), f.Describe(), Dims(f), Fixed(g.s1 - g.s0, 2),
           Fixed(g.s0, 1) + ".." + Fixed(g.s1, 1), format::Vec(in.p, 1), format::Vec(out.p, 1),
           format::Vec(out.f.t, 3), Fixed(in.bore_radius, 2) + "/" + Fixed(out.bore_radius, 2)});
  }
  t.Print(os);
  const auto [lo, hi] = route.Bounds();
  os << "\ncentreline length: " << Fixed(route.length(), 2) << " mm over " << net.fittings.size()
     << " fittings\n";
  os << "bounding box of the bore: " << format::Vec(lo, 1) << " .. " << format::Vec(hi, 1)
     << " mm\n";
  os << "roll reference (mu = 0): " << route.mu_reference() << "\n";
  if (net.warnings.empty()) {
    os << "warnings: none\n";
  } else {
    os << "warnings:\n";
    for (const auto& warning : net.warnings) os << "  " << warning.ToString() << "\n";
  }
}

}  // namespace pipeclimb::records
