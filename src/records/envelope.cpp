// pipeclimb-envelope/1: per module the front/rear compression, tilt, rollers in contact and
// normal force, as ranges per fitting and over the route (JSON, text), or along s (CSV).
#include <algorithm>
#include <limits>
#include <ostream>

#include "core/format.h"
#include "core/ids.h"
#include "core/table.h"
#include "records/records.h"

namespace pipeclimb::records {
namespace {
using format::Fixed;
using format::Round;
constexpr int kNoStation = 1 << 30;

void RangeJson(JsonWriter& w, const Envelope::Range& r, int module) {
  w.BeginObject()
      .Field("compression_max_mm", Round(r.c_max, 4))
      .Field("compression_min_mm", Round(r.c_min, 4))
      .Field("contacts_min", r.contacts_min)
      .Field("id", TrackName(module))
      .Field("normal_max_n", Round(r.n_max, 3))
      .Field("tilt_max_deg", Round(r.tilt_max, 4))
      .EndObject();
}

std::string RangeText(const Envelope::Range& r) {
  return Fixed(r.c_min, 2) + ".." + Fixed(r.c_max, 2) + " mm, tilt " + Fixed(r.tilt_max, 2) +
         "°, " + std::to_string(r.contacts_min) + "+ rollers";
}
}  // namespace

Envelope::Range::Range()
    : c_min(std::numeric_limits<double>::infinity()),
      c_max(-std::numeric_limits<double>::infinity()),
      contacts_min(kNoStation) {}

void Envelope::Range::Add(const mechanics::ModuleState& m) {
  c_min = std::min({c_min, m.c_front, m.c_rear});
  c_max = std::max({c_max, m.c_front, m.c_rear});
  tilt_max = std::max(tilt_max, m.tilt_deg);
  contacts_min = std::min(contacts_min, m.contacts);
  n_max = std::max(n_max, m.normal_n);
}

bool Envelope::Range::empty() const { return contacts_min == kNoStation; }

Envelope::Envelope(const network::Route& route, double step_mm)
    : route_(route), step_mm_(step_mm) {}

void Envelope::BeginOrientation(double mu_deg, const verdicts::Traversal& t) {
  Orientation o;
  o.mu_deg = mu_deg;
  o.reach_mm = t.reach_s;
  o.complete = t.complete;
  if (t.failure_pose) o.stops = std::string(verdicts::ToString(t.failure));
  o.fittings.resize(route_.network().fittings.size());
  orientations_.push_back(std::move(o));
}

void Envelope::Add(const mechanics::PoseState& p) {
  Orientation& o = orientations_.back();
  for (int i = 0; i < 3; ++i) {
    o.fittings[p.fitting][i].Add(p.modules[i]);
    o.route[i].Add(p.modules[i]);
  }
}

void Envelope::WriteJson(JsonWriter& w) const {
  const network::Network& net = route_.network();
  w.BeginObject()
      .Field("file", net.file)
      .Field("format", "pipeclimb-envelope/2")
      .Field("name", net.name);
  w.Key("orientations").BeginArray();
  for (const auto& o : orientations_) {
    w.BeginObject().Field("complete", o.complete).Key("fittings").BeginArray();
    for (size_t f = 0; f < o.fittings.size(); ++f) {
      if (o.fittings[f][0].empty()) continue;  // no station in it
      w.BeginObject().Field("index", f).Key("modules").BeginArray();
      for (int i = 0; i < 3; ++i) RangeJson(w, o.fittings[f][i], i);
      w.EndArray().Field("type", network::ToString(net.fittings[f].type())).EndObject();
    }
    w.EndArray().Field("mu_deg", o.mu_deg);
    w.Field("reach_mm", Round(o.reach_mm, 2)).Key("route").BeginArray();
    for (int i = 0; i < 3; ++i) RangeJson(w, o.route[i], i);
    w.EndArray().Key("stops");
    if (o.stops.empty())
      w.Null();
    else
      w.Value(o.stops);
    w.EndObject();
  }
  w.EndArray().Field("step_mm", step_mm_).EndObject();
}

void Envelope::WriteText(std::ostream& os) const {
  const network::Network& net = route_.network();
  os << net.name << "  (" << net.file << ")\n";
  for (const auto& o : orientations_) {
    os << "\nmu = " << Fixed(o.mu_deg, 1)
       << " deg (compression min..max over front and rear linkages)";
    if (!o.complete)
      os << ": stops at s = " << Fixed(o.reach_mm, 2) << " mm (" << o.stops
         << " fails; nothing beyond is shown)";
    os << "\n";
    TextTable t({"#", "fitting", "module A", "module B", "module C"});
    for (size_t f = 0; f < o.fittings.size(); ++f) {
      if (o.fittings[f][0].empty()) continue;
      t.Add({std::to_string(f), net.fittings[f].Describe(), RangeText(o.fittings[f][0]),
             RangeText(o.fittings[f][1]), RangeText(o.fittings[f][2])});
    }
    t.Add({"", "route", RangeText(o.route[0]), RangeText(o.route[1]), RangeText(o.route[2])});
    t.Print(os);
  }
}

void WriteEnvelopeCsvHeader(std::ostream& os) {
  os << "mu_deg,s_mm,index,type,module,c_front_mm,c_rear_mm,tilt_deg,contacts,normal_n,"
        "delta_e1_mm,delta_e2_mm,tilt_e1_deg,tilt_e2_deg,stop_front_n,stop_rear_n,"
        "chassis_clearance_mm\n";
}

void WriteEnvelopeCsvRow(std::ostream& os, const network::Route& route, double mu_deg,
                         const mechanics::PoseState& p) {
  const auto type = network::ToString(route.network().fittings[p.fitting].type());
  for (int i = 0; i < 3; ++i) {
    const auto& m = p.modules[i];
    os << mu_deg << "," << Fixed(p.s, 3) << "," << p.fitting << "," << type << "," << TrackLetter(i)
       << "," << Fixed(m.c_front, 4) << "," << Fixed(m.c_rear, 4) << "," << Fixed(m.tilt_deg, 4)
       << "," << m.contacts << "," << Fixed(m.normal_n, 3) << "," << Fixed(p.delta_e1, 4) << ","
       << Fixed(p.delta_e2, 4) << "," << Fixed(p.tilt_e1_deg, 4) << "," << Fixed(p.tilt_e2_deg, 4)
       << "," << Fixed(m.stop_front_n, 3) << "," << Fixed(m.stop_rear_n, 3) << ","
       << Fixed(p.chassis_clearance_mm, 3) << "\n";
  }
}

}  // namespace pipeclimb::records
