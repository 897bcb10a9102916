// pipeclimb-check/1: the verdicts with their margins, the worst orientation and module, where,
// and per orientation each check's status and margin.
#include <cmath>
#include <ostream>

#include "core/format.h"
#include "core/ids.h"
#include "core/table.h"
#include "records/records.h"

namespace pipeclimb::records {
namespace {
using format::Fixed;
using format::Round;

void VerdictJson(JsonWriter& w, const verdicts::Verdict& v, bool detail) {
  w.BeginObject();
  if (std::isfinite(v.margin))
    w.Field("margin", Round(v.margin, 4));
  else
    w.Key("margin").Null();
  if (detail) {
    w.Field("message", v.message);
    w.Key("module");
    if (v.module >= 0)
      w.Value(TrackName(v.module));
    else
      w.Null();
    w.Field("mu_deg", v.mu_deg);
  }
  w.Field("name", v.name()).Field("status", verdicts::ToString(v.status)).Field("unit", v.unit);
  if (detail)
    w.Key("where")
        .BeginObject()
        .Field("index", v.index)
        .Field("s_mm", Round(v.s_mm, 2))
        .Field("type", v.type)
        .EndObject();
  w.EndObject();
}
}  // namespace

void WriteCheckJson(JsonWriter& w, const CheckRun& c) {
  const network::Network& net = c.route->network();
  const bool failed = c.result->Failed(c.strict);
  w.BeginObject().Key("checks").BeginArray();
  for (const auto& v : c.result->worst) VerdictJson(w, v, true);
  w.EndArray().Field("file", net.file).Field("format", "pipeclimb-check/1").Field("name", net.name);
  w.Key("orientations").BeginArray();
  for (const auto& [mu, vs] : c.result->by_orientation) {
    w.BeginObject().Key("checks").BeginArray();
    for (const auto& v : vs) VerdictJson(w, v, false);
    w.EndArray().Field("mu_deg", mu).EndObject();
  }
  w.EndArray();
  w.Field("step_mm", c.step_mm)
      .Field("strict", c.strict)
      .Field("verdict", failed ? "fail" : "pass");
  w.Field("wall", c.wall).EndObject();
}

void WriteCheckText(std::ostream& os, const CheckRun& c) {
  const network::Network& net = c.route->network();
  const bool failed = c.result->Failed(c.strict);
  int warns = 0;
  for (const auto& v : c.result->worst) warns += v.status == verdicts::Status::kWarn;
  os << net.name << "  (" << net.file << "): " << (failed ? "FAIL" : "PASS");
  if (warns) os << " (" << warns << " warning" << (warns > 1 ? "s" : "") << ")";
  os << "\n"
     << c.orientations << " orientations, body-centre stations every " << Fixed(c.step_mm, 2)
     << " mm, robot " << c.robot_name << "\n\n";
  TextTable t({"check", "status", "margin", "worst mu", "module", "where", "detail"});
  for (const auto& v : c.result->worst)
    t.Add({std::string(v.name()), std::string(verdicts::ToString(v.status)),
           std::isfinite(v.margin) ? Fixed(v.margin, v.unit == "deg" ? 3 : 2) + " " + v.unit : "-",
           Fixed(v.mu_deg, 0), v.module >= 0 ? TrackName(v.module) : "-",
           v.index >= 0
               ? "route[" + std::to_string(v.index) + "] " + v.type + " s=" + Fixed(v.s_mm, 0)
               : "-",
           v.message});
  t.Print(os);
}

}  // namespace pipeclimb::records
