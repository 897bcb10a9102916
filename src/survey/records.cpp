// The survey's record, pipeclimb-survey/1 (docs/formats.md, "survey"): JSON, CSV per component
// and the planner's text summary.
#include <filesystem>
#include <ostream>

#include "core/format.h"
#include "core/table.h"
#include "survey/survey.h"

namespace pipeclimb::survey {
namespace {

std::string Stem(const std::string& f) { return std::filesystem::path(f).filename().string(); }

void WriteBand(JsonWriter& w, std::string_view key, const Band& b) {
  w.Key(key).BeginArray();
  for (const auto& iv : b)
    w.BeginArray().Value(format::Round(iv[0], 2)).Value(format::Round(iv[1], 2)).EndArray();
  w.EndArray();
}

std::string BandText(const Band& b) {
  if (b.empty()) return "none";
  std::string s;
  for (const auto& iv : b)
    s += (s.empty() ? "" : ", ") + (iv[0] == iv[1]
                                        ? format::Fixed(iv[0], 1)
                                        : format::Fixed(iv[0], 1) + "-" + format::Fixed(iv[1], 1));
  return s + "°";
}

void WriteVerdict(JsonWriter& w, std::string_view key, const std::optional<verdicts::Verdict>& v) {
  w.Key(key);
  if (!v) {
    w.Null();
    return;
  }
  w.BeginObject();
  w.Field("check", v->name());
  w.Field("index", v->index);
  w.Field("margin", format::Round(v->margin, 4));
  w.Field("message", v->message);
  w.Key("module");
  if (v->module >= 0)
    w.Value(std::string(1, static_cast<char>('A' + v->module)));
  else
    w.Null();
  w.Field("s_mm", format::Round(v->s_mm, 2)).Field("type", v->type).Field("unit", v->unit);
  w.EndObject();
}

std::string LaunchName(const Result& r, int e) {
  const pcf::End& end = r.launch_points[e].end;
  return "L" + std::to_string(e + 1) + " (" + end.component + " at " + Stem(end.file) + ":" +
         std::to_string(end.line) + ")";
}

}  // namespace

void WriteSurveyJson(JsonWriter& w, const Result& r) {
  w.BeginObject();
  w.Key("components").BeginArray();
  for (const Cover& c : r.components) {
    w.BeginObject();
    w.Field("blocked_by", c.blocked_by).Field("covered", c.covered);
    w.Field("file", c.component.file);
    w.Key("from").BeginArray();
    for (const auto& f : c.from) {
      w.BeginObject();
      WriteBand(w, "band_deg", f.band_deg);
      w.Field("launch_point", f.launch + 1);
      w.EndObject();
    }
    w.EndArray();
    w.Field("keyword", c.component.keyword)
        .Field("length_mm", format::Round(c.component.length_mm, 2));
    w.Field("line", c.component.line);
    w.EndObject();
  }
  w.EndArray();
  w.Key("coverage").BeginObject();
  w.Field("components_covered", r.components_covered)
      .Field("components_total", static_cast<int>(r.components.size()))
      .Field("covered_length_mm", format::Round(r.covered_length_mm, 1))
      .Field("length_fraction",
             format::Round(r.total_length_mm > 0 ? r.covered_length_mm / r.total_length_mm : 0, 4))
      .Field("total_length_mm", format::Round(r.total_length_mm, 1));
  w.EndObject();
  w.Key("files").BeginArray();
  for (const auto& f : r.files) w.Value(f);
  w.EndArray();
  w.Field("format", "pipeclimb-survey/1");
  w.Key("launch_points").BeginArray();
  for (size_t e = 0; e < r.launch_points.size(); ++e) {
    const LaunchPoint& lp = r.launch_points[e];
    w.BeginObject();
    w.Field("component", lp.end.component).Field("file", lp.end.file);
    w.Field("id", static_cast<int>(e + 1)).Field("id_mm", format::Round(lp.id_mm, 3));
    w.Field("line", lp.end.line).Field("nominal_bore", lp.end.bore).Field("pipe", lp.pipe);
    w.Vec3("point_mm", format::Round(lp.end.point_mm.x(), 3), format::Round(lp.end.point_mm.y(), 3),
           format::Round(lp.end.point_mm.z(), 3));
    w.Key("route");
    if (lp.route >= 0)
      w.Value(lp.route + 1);
    else
      w.Null();
    w.Field("what", lp.what).Field("why_no_route", lp.why);
    w.EndObject();
  }
  w.EndArray();
  w.Key("mus_deg").BeginArray();
  for (double m : r.mus) w.Value(m);
  w.EndArray();
  w.Key("opened").BeginArray();
  for (const auto& o : r.opened) w.Value(o);
  w.EndArray();
  w.Field("poses", r.poses);
  w.Key("recommended_launch_points").BeginArray();
  for (const Pick& p : r.recommended) {
    w.BeginObject();
    w.Field("adds_mm", format::Round(p.adds_mm, 1))
        .Field("covered_fraction", format::Round(p.covered_fraction, 4))
        .Field("launch_point", p.launch + 1)
        .Field("mu_deg", p.mu_deg);
    w.EndObject();
  }
  w.EndArray();
  w.Field("robot", r.robot_name);
  w.Key("routes").BeginArray();
  for (size_t k = 0; k < r.routes.size(); ++k) {
    const Route& rt = r.routes[k];
    w.BeginObject();
    w.Key("components").BeginArray();
    for (const auto& rc : rt.path) {
      const pcf::PlantComponent& c = r.components[rc.component].component;
      w.BeginObject().Field("file", c.file).Field("line", c.line);
      w.Field("s0_mm", format::Round(rc.s0_mm, 2))
          .Field("s1_mm", format::Round(rc.s1_mm, 2))
          .EndObject();
    }
    w.EndArray();
    w.Field("direction", "into the line from the launch point");
    w.Field("end_s_mm", format::Round(rt.end_s_mm, 2)).Field("ends", rt.ends);
    w.Field("from", rt.from + 1).Field("length_mm", format::Round(rt.length_mm, 2));
    w.Key("orientations").BeginArray();
    for (const Drive& d : rt.drives) {
      w.BeginObject();
      WriteVerdict(w, "back_failure", d.back_failure);
      w.Field("back_mu_deg", format::Round(d.back_mu_deg, 4))
          .Field("back_reach_mm", format::Round(d.back_reach_mm, 2));
      w.Field("complete", d.complete);
      WriteVerdict(w, "first_failure", d.first_failure);
      w.Field("mu_deg", d.mu_deg).Field("reach_mm", format::Round(d.reach_mm, 2));
      w.Field("retrievable", d.retrievable).Field("returns", d.returns);
      w.EndObject();
    }
    w.EndArray();
    WriteBand(w, "pass_band_deg", rt.pass_band_deg);
    w.Field("poses", rt.poses);
    w.Key("recommended_mu_deg");
    if (rt.recommended_mu_deg)
      w.Value(*rt.recommended_mu_deg);
    else
      w.Null();
    int n = 0;
    for (const Drive& d : rt.drives) n += d.retrievable;
    w.Field("retrievable", n == static_cast<int>(rt.drives.size()));
    w.Field("retrievable_orientations", n);
    WriteBand(w, "round_trip_band_deg", rt.round_trip_band_deg);
    w.Field("start_s_mm", format::Round(rt.start_s_mm, 2));
    w.Key("to");
    if (rt.to >= 0)
      w.Value(rt.to + 1);
    else
      w.Null();
    w.EndObject();
  }
  w.EndArray();
  w.Field("step_mm", r.step_mm);
  w.Key("warnings").BeginArray();
  for (const auto& wn : r.warnings) w.Value(wn.ToString());
  w.EndArray();
  w.EndObject();
}

void WriteSurveyCsv(std::ostream& os, const Result& r) {
  os << "file,line,component,length_mm,covered,from,blocked_by\n";
  auto quote = [](const std::string& s) { return CsvQuoted(s); };
  for (const Cover& c : r.components) {
    std::string from;
    for (const auto& f : c.from)
      from += (from.empty() ? "" : "; ") + ("L" + std::to_string(f.launch + 1)) + " " +
              BandText(f.band_deg);
    os << quote(c.component.file) << "," << c.component.line << "," << c.component.keyword << ","
       << format::Fixed(c.component.length_mm, 2) << "," << (c.covered ? 1 : 0) << ","
       << quote(from) << "," << quote(c.blocked_by) << "\n";
  }
}

void WriteSurveyText(std::ostream& os, const Result& r) {
  std::string files;
  for (const auto& f : r.files) files += (files.empty() ? "" : ", ") + Stem(f);
  os << "Survey of " << files << " (" << r.components.size() << " components, "
     << format::Fixed(r.total_length_mm / 1000, 1) << " m), robot " << r.robot_name << ", "
     << r.mus.size() << " orientations\n";
  if (!r.opened.empty()) {
    os << "Taken out of the line to insert the robot:";
    for (const auto& o : r.opened) os << " " << o;
    os << "\n";
  }
  const double frac = r.total_length_mm > 0 ? r.covered_length_mm / r.total_length_mm : 0;
  os << "Coverage: " << format::Fixed(100 * frac, 1) << " % of the length ("
     << format::Fixed(r.covered_length_mm / 1000, 1) << " m; " << r.components_covered << " of "
     << r.components.size() << " components), inspected there and back\n";
  if (r.recommended.empty()) {
    os << "Recommended: no launch point gets the robot in and out again\n";
  } else {
    os << "Recommended launch points (greedy set cover):\n";
    for (const Pick& p : r.recommended)
      os << "  " << LaunchName(r, p.launch) << " at roll " << format::Fixed(p.mu_deg, 1) << "°: +"
         << format::Fixed(p.adds_mm / 1000, 1) << " m, "
         << format::Fixed(100 * p.covered_fraction, 1) << " % covered\n";
  }
  os << "\nLaunch points and their routes:\n";
  TextTable t({"launch", "what", "pipe", "route", "length m", "ends", "pass band", "round trip",
               "retrievable"});
  for (size_t e = 0; e < r.launch_points.size(); ++e) {
    const LaunchPoint& lp = r.launch_points[e];
    if (lp.route < 0) {
      t.Add({LaunchName(r, static_cast<int>(e)), lp.what, "", "none", "", lp.why, "", "", ""});
      continue;
    }
    const Route& rt = r.routes[lp.route];
    int n = 0;
    for (const Drive& d : rt.drives) n += d.retrievable;
    t.Add({LaunchName(r, static_cast<int>(e)), lp.what, lp.pipe, std::to_string(lp.route + 1),
           format::Fixed(rt.length_mm / 1000, 1), rt.ends, BandText(rt.pass_band_deg),
           BandText(rt.round_trip_band_deg),
           std::to_string(n) + "/" + std::to_string(rt.drives.size())});
  }
  t.Print(os);
  // Blocking spots: each route's first failure at its farthest-reaching roll.
  os << "\nWhere the robot stops (each route at the roll that gets farthest):\n";
  for (const Route& rt : r.routes) {
    const Drive* best = Farthest(rt);
    if (!best) continue;
    if (best->complete) {
      os << "  L" << rt.from + 1 << ": reaches the end (" << rt.ends << ")";
    } else if (best->first_failure) {
      os << "  L" << rt.from + 1 << ": " << best->first_failure->name() << " fails at s "
         << format::Fixed(best->first_failure->s_mm, 0) << " mm (roll "
         << format::Fixed(best->mu_deg, 1) << "°): " << best->first_failure->message;
    }
    int lost = 0;
    for (const Drive& d : rt.drives) lost += !d.retrievable;
    if (lost) os << "; NOT retrievable at " << lost << " of " << rt.drives.size() << " rolls";
    os << "\n";
  }
  int uncovered = 0;
  for (const Cover& c : r.components) uncovered += !c.covered;
  if (uncovered) {
    os << "\nNot covered (" << uncovered << " components):\n";
    // Runs of consecutive uncovered components with the same reason, one line each.
    for (size_t i = 0; i < r.components.size();) {
      if (r.components[i].covered) {
        ++i;
        continue;
      }
      size_t j = i;
      double len = 0;
      while (j < r.components.size() && !r.components[j].covered &&
             r.components[j].blocked_by == r.components[i].blocked_by &&
             r.components[j].component.file == r.components[i].component.file) {
        len += r.components[j].component.length_mm;
        ++j;
      }
      const auto& a = r.components[i].component;
      const auto& b = r.components[j - 1].component;
      os << "  " << Stem(a.file) << " lines " << a.line;
      if (j - 1 > i) os << "-" << b.line;
      os << " (" << (j - i) << " components, " << format::Fixed(len / 1000, 1)
         << " m): " << r.components[i].blocked_by << "\n";
      i = j;
    }
  }
}

}  // namespace pipeclimb::survey
