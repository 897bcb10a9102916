// pipeclimb-paths/1: per fitting and per track the path length, speed ratio and 3-OOD speed, the
// totals, when the body centre enters and leaves each fitting, and the widest spread of speeds.
#include <ostream>

#include "core/format.h"
#include "core/ids.h"
#include "core/table.h"
#include "records/records.h"

namespace pipeclimb::records {
namespace {
using format::Fixed;
using format::Round;
}  // namespace

Paths MakePaths(const network::Route& route, const robot::Robot& robot,
                const std::vector<double>& mus) {
  Paths p;
  p.route = &route;
  p.robot_name = robot.name;
  p.timeline = kinematics::MakeTimeline(route, robot);
  p.orientations.reserve(mus.size());
  for (double mu : mus) {
    p.orientations.push_back(kinematics::ComputePaths(route, robot, p.timeline, mu));
    if (p.orientations.back().widest_spread > p.orientations[p.worst].widest_spread)
      p.worst = static_cast<int>(p.orientations.size()) - 1;
  }
  return p;
}

void WritePathsJson(JsonWriter& w, const Paths& p) {
  const network::Network& net = p.route->network();
  const kinematics::Timeline& tl = p.timeline;
  w.BeginObject();
  w.Field("body_end_s_mm", Round(tl.end_s_mm, 3))
      .Field("body_speed_mm_s", Round(tl.body_speed_mm_s, 4))
      .Field("body_start_s_mm", Round(tl.start_s_mm, 3))
      .Field("centerline_length_mm", Round(p.route->length(), 3))
      .Field("file", net.file)
      .Field("format", "pipeclimb-paths/1")
      .Field("name", net.name);
  // Each fitting's description and type once, not once per orientation.
  std::vector<std::string> description, type;
  for (const auto& f : net.fittings) {
    description.push_back(f.Describe());
    type.emplace_back(network::ToString(f.type()));
  }
  w.Key("orientations").BeginArray();
  for (const auto& o : p.orientations) {
    w.BeginObject().Field("mu_deg", o.mu_deg);
    w.Key("segments").BeginArray();
    for (const auto& f : o.fittings) {
      w.BeginObject().Field("centerline_mm", Round(f.centerline_mm, 4));
      if (f.corner) w.Field("corner", true);
      w.Field("description", description[f.index])
          .Field("index", f.index)
          .Field("t_enter_s", Round(f.t_enter_s, 3));
      w.Field("t_leave_s", Round(f.t_leave_s, 3));
      w.Key("tracks").BeginArray();
      for (int i = 0; i < 3; ++i)
        w.BeginObject()
            .Field("id", TrackName(i))
            .Field("path_mm", Round(f.tracks[i].path_mm, 4))
            .Field("speed_mm_s", Round(f.tracks[i].speed_mm_s, 4))
            .Field("speed_ratio", Round(f.tracks[i].speed_ratio, 6))
            .EndObject();
      w.EndArray();
      w.Field("type", type[f.index]).EndObject();
    }
    w.EndArray();
    w.Key("tracks").BeginArray();
    for (int i = 0; i < 3; ++i)
      w.BeginObject()
          .Field("id", TrackName(i))
          .Field("path_mm", Round(o.total_path_mm[i], 4))
          .EndObject();
    w.EndArray();
    w.Key("widest")
        .BeginObject()
        .Field("index", o.widest_fitting)
        .Field("speed_ratio_spread", Round(o.widest_spread, 6))
        .EndObject();
    w.EndObject();
  }
  w.EndArray();
  const auto& wo = p.orientations[p.worst];
  w.Field("robot", p.robot_name).Field("traverse_time_s", Round(tl.traverse_time_s, 3));
  w.Key("worst")
      .BeginObject()
      .Field("index", wo.widest_fitting)
      .Field("mu_deg", wo.mu_deg)
      .Field("speed_ratio_spread", Round(wo.widest_spread, 6))
      .Field("speed_spread_mm_s", Round(wo.widest_spread * tl.body_speed_mm_s, 4))
      .Field("type", network::ToString(net.fittings[wo.widest_fitting].type()))
      .EndObject();
  w.EndObject();
}

void WritePathsCsvHeader(std::ostream& os) {
  os << "network,mu_deg,index,type,centerline_mm,track,path_mm,speed_ratio,speed_mm_s,t_enter_s,"
        "t_leave_s\n";
}

void WritePathsCsv(std::ostream& os, const Paths& p) {
  const network::Network& net = p.route->network();
  const std::string name = CsvQuoted(net.name);
  for (const auto& o : p.orientations)
    for (const auto& f : o.fittings)
      for (int i = 0; i < 3; ++i)
        os << name << "," << o.mu_deg << "," << f.index << ","
           << network::ToString(net.fittings[f.index].type()) << "," << Fixed(f.centerline_mm, 4)
           << "," << TrackLetter(i) << "," << Fixed(f.tracks[i].path_mm, 4) << ","
           << Fixed(f.tracks[i].speed_ratio, 6) << "," << Fixed(f.tracks[i].speed_mm_s, 4) << ","
           << Fixed(f.t_enter_s, 3) << "," << Fixed(f.t_leave_s, 3) << "\n";
}

void WritePathsText(std::ostream& os, const Paths& p) {
  const network::Network& net = p.route->network();
  const kinematics::Timeline& tl = p.timeline;
  os << net.name << "  (" << net.file << ")\n";
  os << "body speed " << Fixed(tl.body_speed_mm_s, 2)
     << " mm/s; the body centre runs from s = " << Fixed(tl.start_s_mm, 1) << " to "
     << Fixed(tl.end_s_mm, 1) << " mm in " << Fixed(tl.traverse_time_s, 2) << " s\n";
  for (const auto& o : p.orientations) {
    os << "\nmu = " << Fixed(o.mu_deg, 1) << " deg\n";
    TextTable t({"#", "fitting", "centreline mm", "path A/B/C mm", "ratio A:B:C",
                 "speed A/B/C mm/s", "body in..out s"});
    for (const auto& f : o.fittings) {
      const auto& tr = f.tracks;
      t.Add({std::to_string(f.index),
             net.fittings[f.index].Describe() + (f.corner ? " (corner)" : ""),
             Fixed(f.centerline_mm, 2),
             Fixed(tr[0].path_mm, 2) + " / " + Fixed(tr[1].path_mm, 2) + " / " +
                 Fixed(tr[2].path_mm, 2),
             Fixed(tr[0].speed_ratio, 4) + " : " + Fixed(tr[1].speed_ratio, 4) + " : " +
                 Fixed(tr[2].speed_ratio, 4),
             Fixed(tr[0].speed_mm_s, 2) + " / " + Fixed(tr[1].speed_mm_s, 2) + " / " +
                 Fixed(tr[2].speed_mm_s, 2),
             Fixed(f.t_enter_s, 1) + ".." + Fixed(f.t_leave_s, 1)});
    }
    t.Add({"", "total", Fixed(p.route->length(), 2),
           Fixed(o.total_path_mm[0], 2) + " / " + Fixed(o.total_path_mm[1], 2) + " / " +
               Fixed(o.total_path_mm[2], 2),
           "", "", "0.0.." + Fixed(tl.traverse_time_s, 1)});
    t.Print(os);
  }
  const auto& w = p.orientations[p.worst];
  os << "\nworst orientation: mu = " << Fixed(w.mu_deg, 1) << " deg, route[" << w.widest_fitting
     << "] (" << net.fittings[w.widest_fitting].Describe() << "): track speeds differ by "
     << Fixed(w.widest_spread, 4)
     << " x body speed = " << Fixed(w.widest_spread * tl.body_speed_mm_s, 2) << " mm/s\n";
}

}  // namespace pipeclimb::records
