// The PCF import: options, decoding, records, the pipeline, bores, the joint graph, the route,
// its fittings, and the result validated by the network builder with PCF lines as locations.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/files.h"
#include "core/limits.h"
#include "core/units.h"
#include "network/route.h"
#include "pcf/detail.h"
#include "standards/standards.h"

namespace pipeclimb::pcf {
namespace {

using namespace detail;
using network::Route;
using network::Segment;

double DistanceToRoute(const Route& route, const Vec3& q) {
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

class Importer {
 public:
  Importer(const std::string& file, const Options& opt) {
    ctx_.file = file;
    ctx_.opt = opt;
  }

  Import Run(const std::string& raw_text) {
    // The options first: they are the user's input too.
    if (!(ctx_.opt.tolerance_mm >= 0.001) || ctx_.opt.tolerance_mm > 100)
      throw OptionError("tolerance_mm", Num(ctx_.opt.tolerance_mm, 4) +
                                            " is outside the allowed range [0.001, 100] mm");
    CheckSchedule();
    std::string text = raw_text;
    if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
    if (!ValidUtf8(text)) text = Latin1ToUtf8(text);
    if (!LooksLikePcf(text))
      throw InputError(
          ctx_.file, {}, "",
          "is not a piping PCF file: it has no ISOGEN-FILES, UNITS-BORE, UNITS-CO-ORDS or "
          "PIPELINE-REFERENCE record (a .pcf can also be an FPGA pin file or a VPN "
          "profile); a network file is JSON (pipeclimb-network/1)");
    ctx_.parsed = ParseRecords(ctx_.file, Tokenize(text, ctx_.file));
    ctx_.warnings = ctx_.parsed.warnings;
    SelectPipeline();
    ctx_.bores.emplace(ctx_.file, ctx_.parsed.bore_inch, ctx_.opt.schedule, &ctx_.warnings);
    ctx_.graph = BuildGraph(ctx_.parsed.comps, ctx_.selected, ctx_.opt.tolerance_mm);
    CollectEnds(ctx_);
    CheckBendGeometry();
    const RouteChoice choice = ChooseRoute(ctx_);
    ReportGraphWarnings(ctx_, choice.path);
    const Emitted emitted = EmitRoute(ctx_, choice.path);
    return Finish(choice, emitted);
  }

 private:
  void CheckSchedule() {
    bool known = false;
    for (const auto& n : standards::PipeNpsList())
      for (const auto& s : standards::SchedulesFor(n))
        known = known || Upper(s) == Upper(ctx_.opt.schedule);
    if (known) return;
    std::set<std::string> all;
    for (const auto& n : standards::PipeNpsList())
      for (const auto& s : standards::SchedulesFor(n)) all.insert(s);
    std::string list;
    for (const auto& s : all) list += (list.empty() ? "" : ", ") + s;
    throw OptionError("schedule",
                      "\"" + ctx_.opt.schedule +
                          "\" is not an ASME B36.10M/B36.19M schedule (allowed: " + list + ")");
  }

  void SelectPipeline() {
    const auto& pl = ctx_.parsed.pipelines;
    std::string names;
    for (const auto& p : pl) names += (names.empty() ? "" : ", ") + ("\"" + p.name + "\"");
    int chosen = 0;
    if (ctx_.opt.pipeline == "all") {
      chosen = -1;
    } else if (!ctx_.opt.pipeline.empty()) {
      chosen = -2;
      for (size_t i = 0; i < pl.size(); ++i)
        if (pl[i].name == ctx_.opt.pipeline) chosen = static_cast<int>(i);
      if (chosen == -2)
        throw OptionError("pipeline", "\"" + ctx_.opt.pipeline +
                                          "\" is not a PIPELINE-REFERENCE in " + ctx_.file +
                                          " (allowed: " + (names.empty() ? "none" : names) +
                                          ", or all)");
    } else if (pl.size() > 1) {
      ctx_.warnings.push_back({ctx_.file, ctx_.At(pl[0].line), "PIPELINE-REFERENCE",
                               "the file holds " + std::to_string(pl.size()) + " pipelines (" +
                                   names + "); imported the first, \"" + pl[0].name +
                                   "\" (choose with --pipeline NAME, or --pipeline all)"});
    }
    for (size_t i = 0; i < ctx_.parsed.comps.size(); ++i) {
      int p = ctx_.parsed.comps[i].pipeline;
      // Components before any PIPELINE-REFERENCE belong to the first pipeline.
      if (chosen == -1 || std::max(p, 0) == chosen) ctx_.selected.push_back(static_cast<int>(i));
    }
    ctx_.pipeline_name = chosen == -1 ? "all" : (pl.empty() ? "(unnamed)" : pl[chosen].name);
    if (ctx_.selected.empty())
      throw InputError(ctx_.file, ctx_.At(pl.empty() ? 0 : pl[std::max(chosen, 0)].line),
                       "PIPELINE-REFERENCE",
                       "pipeline \"" + ctx_.pipeline_name +
                           "\" has no piping components (PIPE, ELBOW, "
                           "TEE, ...); nothing to route");
  }

  // Every elbow and bend of the pipeline: ANGLE and BEND-RADIUS against the END-/CENTRE-POINTs.
  void CheckBendGeometry() {
    for (int ci : ctx_.selected) {
      const Component& c = ctx_.C(ci);
      if (c.role != Role::kCorner || c.end_count != 2) continue;
      const Vec3 a = c.ports[0].p - *c.centre, b = c.ports[1].p - *c.centre;
      const double la = a.norm(), lb = b.norm();
      if (la < 1e-6 || lb < 1e-6) continue;
      const double cosab = std::clamp(a.dot(b) / (la * lb), -1.0, 1.0);
      if (cosab < -0.99999 || cosab > 0.99999) continue;  // reported where the route meets it
      const double deg = 180 - units::Deg(std::acos(cosab));
      const double R = 0.5 * (la + lb) / std::tan(units::Rad(0.5 * deg));
      const bool fitting = c.keyword == "ELBOW" || c.keyword == "BEND";
      if (fitting && std::abs(la - lb) > 0.01 + 1e-3 * std::max(la, lb))
        ctx_.warnings.push_back({ctx_.file, ctx_.At(c.centre_line), c.keyword,
                                 "its legs from the CENTRE-POINT differ (" + Num(la, 2) + " and " +
                                     Num(lb, 2) + " mm); the radius uses their mean"});
      if (c.angle && std::abs(*c.angle / 100.0 - deg) > 0.5) {
        const bool included = std::abs(*c.angle / 100.0 - (180 - deg)) <= 0.5;
        ctx_.warnings.push_back(
            {ctx_.file, ctx_.At(c.angle_line), "ANGLE",
             Num(*c.angle, 0) + " (" + Num(*c.angle / 100.0, 2) + "°) disagrees with the " +
                 c.keyword + " at line " + std::to_string(c.line) +
                 ": its END-POINT/CENTRE-POINT geometry gives a " + Num(deg, 2) + "° turn (R " +
                 Num(R, 2) + " mm)" +
                 (included ? "; " + Num(*c.angle / 100.0, 2) +
                                 "° is the angle between its legs (180° - the turn)"
                           : "") +
                 "; the geometry is used"});
      }
      if (c.bend_radius && std::abs(*c.bend_radius - R) > std::max(1.0, 0.01 * R))
        ctx_.warnings.push_back({ctx_.file, ctx_.At(c.bend_radius_line), "BEND-RADIUS",
                                 Num(*c.bend_radius, 2) + " mm disagrees with the " + c.keyword +
                                     " at line " + std::to_string(c.line) +
                                     ": its geometry gives R = " + Num(R, 2) + " mm for " +
                                     Num(deg, 2) + "°; the geometry is used"});
    }
  }

  Import Finish(const RouteChoice& choice, const Emitted& e) {
    const std::vector<Step>& path = choice.path;
    Import out;
    for (const auto& p : ctx_.parsed.pipelines) out.pipelines.push_back({p.name, p.line});
    out.pipeline = ctx_.pipeline_name;
    for (int ci : ctx_.selected) out.components += !ctx_.C(ci).collapsed;
    std::set<int> on;
    for (const auto& s : path) on.insert(s.comp);
    out.route_components = static_cast<int>(on.size() + e.olets_on_route.size());
    out.open_ends = ctx_.ends;
    out.routes = choice.candidates;
    for (int ci : ctx_.selected) {
      const Component& c = ctx_.C(ci);
      if (c.role != Role::kJunction) continue;
      Junction j{c.line, c.keyword, {}, on.count(ci) > 0};
      for (const auto& p : c.ports) j.ports.push_back(p.name);
      out.junctions.push_back(j);
    }
    out.start_line = ctx_.C(path.front().comp).line;
    out.end_line = ctx_.C(path.back().comp).line;
    out.route_length_estimate_mm = choice.length_mm;
    if (e.route.empty())
      throw InputError(ctx_.file, ctx_.At(out.start_line), "route", "the route has no length");

    const std::string stem = std::filesystem::path(ctx_.file).filename().string();
    network::NetworkSpec& spec = out.spec;
    spec.file = ctx_.file;
    spec.format = "pcf";
    spec.name = ctx_.pipeline_name + " (" + stem + ")";
    spec.description = "Imported from the PCF file " + stem + ", pipeline " + ctx_.pipeline_name +
                       ": the route from the " + ctx_.C(path.front().comp).keyword + " at line " +
                       std::to_string(out.start_line) + " to the " +
                       ctx_.C(path.back().comp).keyword + " at line " +
                       std::to_string(out.end_line) + " (" + std::to_string(out.route_components) +
                       " of " + std::to_string(out.components) + " components" +
                       (e.end_closed ? ", ending closed" : "") + ").";
    const SourceLoc start_loc = ctx_.At(out.start_line);
    spec.start_at = {start_loc, "start"};
    spec.pipe = Located(e.first_pipe.spec, {start_loc, "pipe"});
    spec.start_point = {RoundVec(e.start, 6), {start_loc, "start.point_mm"}};
    spec.start_direction = {RoundVec(e.start_dir, 12), {start_loc, "start.direction"}};
    spec.route = e.route;
    spec.note = " (in the route imported from this PCF)";
    // Validated by the ordinary network builder: the locations are the PCF's lines.
    network::Network net = network::BuildNetwork(spec);
    std::vector<Warning> ws = ctx_.warnings;
    ws.insert(ws.end(), net.warnings.begin(), net.warnings.end());
    net.warnings = ws;
    Route route(net);  // throws (located) on a route that runs into itself
    // How far the file's joints are from the route (drift from rounding, raised radii, ...).
    for (const auto& ex : e.expected) {
      const double d = DistanceToRoute(route, ex.file_point);
      if (d > out.max_deviation_mm) {
        out.max_deviation_mm = d;
        out.max_deviation_line = ex.line;
      }
    }
    if (out.max_deviation_mm > std::max(1.0, ctx_.opt.tolerance_mm))
      net.warnings.push_back(
          {ctx_.file, ctx_.At(out.max_deviation_line), "route",
           "the route passes " + Num(out.max_deviation_mm, 2) +
               " mm from this end point of the file (the largest deviation; see the "
               "warnings above for why)"});
    out.network = std::move(net);
    return out;
  }

  Context ctx_;
};

}  // namespace

Import ImportPcf(const std::string& text, const std::string& file, const Options& options) {
  return Importer(file, options).Run(text);
}

network::Network LoadNetworkFile(const std::string& path, const Options& options,
                                 std::optional<Import>* import) {
  const std::string text = files::ReadInputFile(path, "network file", limits::kMaxNetworkBytes);
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // PCF by content; a .pcf that is not a piping file gets the PCF reader's "not a PCF" error.
  if (LooksLikePcf(text) || ext == ".pcf") {
    Import imp = ImportPcf(text, path, options);
    network::Network net = imp.network;
    if (import) *import = std::move(imp);
    return net;
  }
  return network::ReadNetwork(text, path);
}

network::Network LoadNetworkFile(const std::string& path, const Options& options) {
  return LoadNetworkFile(path, options, nullptr);
}

}  // namespace pipeclimb::pcf
