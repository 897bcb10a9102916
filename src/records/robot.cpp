// pipeclimb-robot/1 (robot show), and the sampled centreline of `export --centerline`.
#include <cmath>
#include <map>
#include <ostream>
#include <sstream>

#include "records/records.h"

namespace pipeclimb::records {
namespace {

std::pair<std::string, std::string> Split(const std::string& key) {
  const size_t dot = key.find('.');
  if (dot == std::string::npos) return {"", key};
  return {key.substr(0, dot), key.substr(dot + 1)};
}

// A field's value, written as a robot file writes it.
using Emit = std::function<void(JsonWriter&)>;

std::map<std::string, std::map<std::string, Emit>> Sections(const robot::Robot& r) {
  std::map<std::string, std::map<std::string, Emit>> s;
  for (const auto& f : robot::NumericFields()) {
    const double v = r.*f.member;
    const auto [sec, name] = Split(f.key);
    s[sec][name] = [v](JsonWriter& w) { w.Value(v); };
  }
  auto list = [](const std::vector<double>& xs) {
    return [xs](JsonWriter& w) {
      w.BeginArray();
      for (double x : xs) w.Value(x);
      w.EndArray();
    };
  };
  s["geometry"]["roller_offsets_mm"] = list(r.roller_offsets_mm);
  s["geometry"]["linkage_offsets_mm"] = list(r.linkage_offsets_mm);
  const int sides = r.chassis_sides;
  s["geometry"]["chassis_sides"] = [sides](JsonWriter& w) { w.Value(sides); };
  return s;
}

}  // namespace

void WriteRobotJson(JsonWriter& w, const robot::Robot& r) {
  auto sections = Sections(r);
  // Top-level keys in ascending order, as every record writes them.
  std::map<std::string, Emit> top;
  for (auto& [name, emit] : sections[""]) top[name] = emit;
  sections.erase("");
  for (auto& [sec, fields] : sections)
    top[sec] = [fields](JsonWriter& jw) {
      jw.BeginObject();
      for (const auto& [name, emit] : fields) {
        jw.Key(name);
        emit(jw);
      }
      jw.EndObject();
    };
  top["format"] = [](JsonWriter& jw) { jw.Value("pipeclimb-robot/1"); };
  top["name"] = [&r](JsonWriter& jw) { jw.Value(r.name); };
  top["sources"] = [&r](JsonWriter& jw) {
    jw.BeginObject();
    for (const auto& [k, v] : r.sources) jw.Field(k, v);
    jw.EndObject();
  };
  w.BeginObject();
  for (const auto& [name, emit] : top) {
    w.Key(name);
    emit(w);
  }
  w.EndObject();
}

std::string RobotValueText(const robot::Robot& r, const std::string& key) {
  auto sections = Sections(r);
  const auto [sec, name] = Split(key);
  std::ostringstream os;
  {
    JsonWriter w(os);
    auto it = sections[sec].find(name);
    if (it == sections[sec].end()) return "";
    // One line, as a value appears in a robot file.
    w.BeginArray();
    it->second(w);
    w.EndArray();
  }
  std::string s = os.str();  // "[\n  value\n]" or "[\n  [\n    ...\n  ]\n]"
  std::string flat;
  bool space = false;
  for (char c : s.substr(1, s.size() - 2)) {
    if (c == '\n' || c == ' ') {
      space = true;
      continue;
    }
    if (space && !flat.empty() && flat.back() != '[' && c != ']') flat += ' ';
    space = false;
    flat += c;
  }
  return flat;
}

double CenterlineSamples(const network::Route& route, double step_mm) {
  double n = 1;
  for (const auto& seg : route.segments()) n += std::max(1.0, std::ceil(seg.length / step_mm));
  return n;
}

void WriteCenterlineCsv(std::ostream& os, const network::Route& route, double step) {
  os.precision(10);
  os << "s_mm,x_mm,y_mm,z_mm,tx,ty,tz,e1x,e1y,e1z,e2x,e2y,e2z,curvature_per_mm,bore_radius_mm,"
        "fitting\n";
  auto row = [&](const network::Pose& p) {
    os << p.s << "," << p.p.x() << "," << p.p.y() << "," << p.p.z() << "," << p.f.t.x() << ","
       << p.f.t.y() << "," << p.f.t.z() << "," << p.f.e1.x() << "," << p.f.e1.y() << ","
       << p.f.e1.z() << "," << p.f.e2.x() << "," << p.f.e2.y() << "," << p.f.e2.z() << ","
       << p.curvature << "," << p.bore_radius << "," << p.fitting << "\n";
  };
  for (const auto& seg : route.segments()) {
    const int n = std::max(1, static_cast<int>(std::ceil(seg.length / step)));
    for (int i = 0; i < n; ++i) row(network::SegmentPose(seg, seg.length * i / n));
  }
  const auto& last = route.segments().back();
  row(network::SegmentPose(last, last.length));
}

}  // namespace pipeclimb::records
