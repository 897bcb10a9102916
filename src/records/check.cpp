// pipeclimb-check/2: per orientation the verdict, the reach and the first failure, each check's
// worst place over the part reached; over the orientations the worst of each check, the pass
// band and the recommended insertion roll (docs/formats.md).
#include <cmath>
#include <map>
#include <ostream>

#include "core/format.h"
#include "core/ids.h"
#include "core/table.h"
#include "records/records.h"

namespace pipeclimb::records {
namespace {
using format::Fixed;
using format::Round;
using verdicts::Status;

void Margin(JsonWriter& w, double m) {
  if (std::isfinite(m))
    w.Field("margin", Round(m, 4));
  else
    w.Key("margin").Null();
}

void Where(JsonWriter& w, const verdicts::Verdict& v) {
  w.Key("where");
  if (v.index < 0) {
    w.Null();
    return;
  }
  w.BeginObject()
      .Field("index", v.index)
      .Field("s_mm", Round(v.s_mm, 2))
      .Field("type", v.type)
      .EndObject();
}

void VerdictJson(JsonWriter& w, const verdicts::Verdict& v, bool detail) {
  w.BeginObject();
  Margin(w, v.margin);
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
  if (detail) Where(w, v);
  w.EndObject();
}

std::string Deg(double v) { return Fixed(v, std::abs(v - std::round(v)) < 1e-9 ? 0 : 1); }

std::string MarginText(const verdicts::Verdict& v) {
  if (!std::isfinite(v.margin)) return "-";
  return Fixed(v.margin, v.unit == "deg" ? 3 : 2) + " " + v.unit;
}

std::string Place(const verdicts::Verdict& v) {
  return v.index >= 0
             ? "route[" + std::to_string(v.index) + "] " + v.type + " s=" + Fixed(v.s_mm, 2)
             : "-";
}
}  // namespace

void WritePassBandJson(JsonWriter& w, const std::vector<std::array<double, 2>>& band_deg,
                       const std::optional<double>& recommended_mu_deg) {
  w.Key("pass_band_deg").BeginArray();
  for (const auto& iv : band_deg)
    w.BeginArray().Value(Round(iv[0], 2)).Value(Round(iv[1], 2)).EndArray();
  w.EndArray();
  w.Key("recommended_mu_deg");
  if (recommended_mu_deg)
    w.Value(*recommended_mu_deg);
  else
    w.Null();
}

void WriteCheckJson(JsonWriter& w, const CheckRun& c) {
  const network::Network& net = c.route->network();
  const verdicts::CheckResult& r = *c.result;
  w.BeginObject().Key("checks").BeginArray();
  for (const auto& v : r.worst) VerdictJson(w, v, true);
  w.EndArray().Field("file", net.file).Field("format", "pipeclimb-check/2");
  w.Field("mu_zero", r.mu_zero).Field("name", net.name);
  w.Key("orientations").BeginArray();
  for (const auto& o : r.orientations) {
    w.BeginObject().Key("checks").BeginArray();
    for (const auto& v : o.checks) VerdictJson(w, v, false);
    w.EndArray().Field("complete", o.complete);
    w.Key("first_failure");
    if (o.first_failure) {
      const verdicts::Verdict& f = *o.first_failure;
      w.BeginObject();
      Margin(w, f.margin);
      w.Field("message", f.message);
      w.Key("module");
      if (f.module >= 0)
        w.Value(TrackName(f.module));
      else
        w.Null();
      w.Field("name", f.name()).Field("unit", f.unit);
      Where(w, f);
      w.EndObject();
    } else {
      w.Null();
    }
    w.Field("mu_deg", o.mu_deg)
        .Field("reach_mm", Round(o.reach_mm, 2))
        .Field("verdict", verdicts::ToString(o.verdict))
        .EndObject();
  }
  w.EndArray();
  WritePassBandJson(w, r.pass_band_deg, r.recommended_mu_deg);
  w.Field("step_mm", c.step_mm).Field("strict", c.strict);
  w.Key("traverse")
      .BeginObject()
      .Field("end_s_mm", Round(r.end_s_mm, 2))
      .Field("start_s_mm", Round(r.start_s_mm, 2))
      .EndObject();
  const bool failed = r.Failed(c.strict);
  w.Field("verdict", failed && r.Overall() == "pass" ? "fail" : r.Overall());
  w.Field("wall", c.wall).EndObject();
}

std::string CheckHeadline(const CheckRun& c) {
  const verdicts::CheckResult& r = *c.result;
  std::string overall(r.Overall());
  for (char& ch : overall) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  if (r.Failed(c.strict) && overall == "PASS") overall = "FAIL";
  const int warns = r.Warnings();
  if (warns) overall += " (" + std::to_string(warns) + " warning" + (warns > 1 ? "s" : "") + ")";
  return overall;
}

std::vector<std::string> CheckSummary(const CheckRun& c) {
  const verdicts::CheckResult& r = *c.result;
  std::vector<std::string> lines;
  // The answer first: which rolls pass, where to insert, where the others stop and why.
  size_t pass = 0;
  for (const auto& o : r.orientations) pass += o.verdict != Status::kFail;
  if (pass > 0) {
    std::string l = "passes for mu ";
    for (size_t i = 0; i < r.pass_band_deg.size(); ++i) {
      const auto& iv = r.pass_band_deg[i];
      l += (i ? ", " : "") + Deg(iv[0]) + (iv[1] > iv[0] ? ".." + Deg(iv[1]) : "");
    }
    l += " deg";
    l += " (" + std::to_string(pass) + " of " + std::to_string(r.orientations.size()) + " asked)";
    if (r.recommended_mu_deg) l += "; insert at mu " + Deg(*r.recommended_mu_deg) + " deg";
    lines.push_back(l);
  } else {
    lines.push_back("no orientation asked passes");
  }
  // The failing orientations, grouped by what stops them and where.
  struct Group {
    double from = 0, to = 0, s_lo = 0, s_hi = 0;
    const verdicts::Verdict* first = nullptr;
  };
  std::vector<Group> groups;
  for (const auto& o : r.orientations) {
    if (!o.first_failure) continue;
    const verdicts::Verdict& f = *o.first_failure;
    if (!groups.empty() && groups.back().first->check == f.check &&
        groups.back().first->index == f.index && o.mu_deg - groups.back().to <= 1.0 + 1e-9) {
      Group& g = groups.back();
      g.to = o.mu_deg;
      g.s_lo = std::min(g.s_lo, f.s_mm);
      g.s_hi = std::max(g.s_hi, f.s_mm);
      continue;
    }
    groups.push_back({o.mu_deg, o.mu_deg, f.s_mm, f.s_mm, &f});
  }
  const size_t shown = std::min<size_t>(groups.size(), 8);
  for (size_t i = 0; i < shown; ++i) {
    const Group& g = groups[i];
    const verdicts::Verdict& f = *g.first;
    lines.push_back(std::string(pass > 0 || i > 0 ? "else " : "") + "mu " + Deg(g.from) +
                    (g.to > g.from ? ".." + Deg(g.to) : "") + " deg stops at s = " +
                    Fixed(g.s_lo, 2) + (g.s_hi - g.s_lo > 0.005 ? ".." + Fixed(g.s_hi, 2) : "") +
                    " mm (route[" + std::to_string(f.index) + "] " + f.type + ") because " +
                    std::string(f.name()) + " fails: " + f.message);
  }
  if (groups.size() > shown)
    lines.push_back("and " + std::to_string(groups.size() - shown) + " more groups of rolls");
  lines.push_back(r.mu_zero);
  return lines;
}

void WriteCheckText(std::ostream& os, const CheckRun& c) {
  const network::Network& net = c.route->network();
  const verdicts::CheckResult& r = *c.result;
  os << net.name << "  (" << net.file << "): " << CheckHeadline(c) << "\n";
  for (const auto& l : CheckSummary(c)) os << l << "\n";
  os << r.orientations.size() << " orientations, robot " << c.robot_name
     << "; events, extremes and the first failure located to " << Fixed(verdicts::kLocateMm, 2)
     << " mm (search from " << Fixed(c.step_mm, 2) << " mm)\n\n";
  TextTable t({"check", "status", "margin", "worst mu", "module", "where", "detail"});
  for (const auto& v : r.worst)
    t.Add({std::string(v.name()), std::string(verdicts::ToString(v.status)), MarginText(v),
           v.status == Status::kUnreached ? "-" : Deg(v.mu_deg),
           v.module >= 0 ? TrackName(v.module) : "-", Place(v), v.message});
  t.Print(os);
}

}  // namespace pipeclimb::records
