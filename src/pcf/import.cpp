// The PCF import: options, decoding, records, the pipeline, bores, the joint graph, the route,
// its fittings, and the result validated by the network builder with PCF lines as locations.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "core/files.h"
#include "core/limits.h"
#include "core/text.h"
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

// A component's centre line for pictures (PlantComponent::lines_mm).
std::vector<std::vector<Vec3>> CentreLines(const Component& c) {
  std::vector<std::vector<Vec3>> lines;
  if (c.ports.empty()) return lines;
  const int ends = std::min<int>(c.end_count, static_cast<int>(c.ports.size()));
  if (ends >= 2 && c.centre && c.role == Role::kCorner) {
    // The circular arc from end to end whose tangents meet at the CENTRE-POINT m: its centre on
    // the corner's bisector, radius T / tan(phi / 2) for the tangent length T and the angle phi
    // between the two tangents at m.
    const Vec3 &a = c.ports[0].p, &m = *c.centre, &b = c.ports[1].p;
    const double ta = (a - m).norm(), tb = (b - m).norm();
    const Vec3 u = ta > 0 ? Vec3((a - m) / ta) : Vec3::Zero(),
               v = tb > 0 ? Vec3((b - m) / tb) : Vec3::Zero();
    const Vec3 w = u + v;
    const double phi = std::acos(std::clamp(u.dot(v), -1.0, 1.0));
    if (ta > 0 && tb > 0 && w.norm() > 1e-9 && phi > 1e-6) {
      const double T = 0.5 * (ta + tb), R = T / std::tan(0.5 * phi);
      const Vec3 centre = m + (T / std::sin(0.5 * phi)) * w.normalized();
      const Vec3 ea = (m + T * u - centre).normalized(), eb = (m + T * v - centre).normalized();
      const double turn = std::acos(std::clamp(ea.dot(eb), -1.0, 1.0));
      const Vec3 perp = (eb - ea.dot(eb) * ea).normalized();
      std::vector<Vec3> arc = {a};
      for (int k = 1; k < 12; ++k) {
        const double t = turn * k / 12.0;
        arc.push_back(centre + R * (std::cos(t) * ea + std::sin(t) * perp));
      }
      arc.push_back(b);
      lines.push_back(std::move(arc));
    } else {
      lines.push_back({a, m, b});
    }
  } else if (ends >= 2) {
    lines.push_back({c.ports[0].p, c.ports[1].p});
  }
  // Branches (a tee's, an olet's) from the centre, or from the run's middle.
  const Vec3 from = c.centre    ? *c.centre
                    : ends >= 2 ? Vec3(0.5 * (c.ports[0].p + c.ports[1].p))
                                : c.ports[0].p;
  for (size_t k = static_cast<size_t>(std::max(ends, 0)); k < c.ports.size(); ++k)
    lines.push_back({from, c.ports[k].p});
  if (lines.empty() && c.centre) lines.push_back({c.ports[0].p, *c.centre});
  return lines;
}

class Importer {
 public:
  Importer(const std::string& file, const Options& opt) {
    ctx_.file = file;
    ctx_.opt = opt;
  }

  Import Run(const std::vector<Source>& sources) {
    // The options first: they are the user's input too.
    if (!(ctx_.opt.tolerance_mm >= 0.001) || ctx_.opt.tolerance_mm > 100)
      throw OptionError("tolerance_mm", Num(ctx_.opt.tolerance_mm, 4) +
                                            " is outside the allowed range [0.001, 100] mm");
    CheckSchedule();
    for (size_t k = 0; k < sources.size(); ++k) {
      std::string text = sources[k].text;
      const std::string& file = sources[k].file;
      if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
      if (!ValidUtf8(text)) text = Latin1ToUtf8(text);
      if (!LooksLikePcf(text))
        throw InputError(
            file, {}, "",
            "is not a piping PCF file: it has no ISOGEN-FILES, UNITS-BORE, UNITS-CO-ORDS or "
            "PIPELINE-REFERENCE record (a .pcf can also be an FPGA pin file or a VPN "
            "profile); a network file is JSON (pipeclimb-network/1)");
      Merge(file, ParseRecords(file, Tokenize(text, file)));
    }
    ctx_.warnings = ctx_.parsed.warnings;
    SelectPipeline();
    ctx_.bores.emplace(ctx_.file, ctx_.parsed.bore_inch, ctx_.opt.schedule, &ctx_.warnings);
    ctx_.bores->locate = [this](int line) {
      return std::make_pair(ctx_.FileOf(line), ctx_.LocalLine(line));
    };
    ctx_.graph = BuildGraph(ctx_.parsed.comps, ctx_.selected, ctx_.opt.tolerance_mm);
    CollectEnds(ctx_);
    CheckBendGeometry();
    RouteChoice choice = ChooseRoute(ctx_);
    if (ctx_.opt.reverse) Reverse(choice);
    ReportGraphWarnings(ctx_, choice.path);
    const Emitted emitted = EmitRoute(ctx_, choice.path);
    return Finish(choice, emitted);
  }

 private:
  // Appends a file's records: its lines numbered on from the files before it.
  void Merge(const std::string& file, Parsed p) {
    Parsed& m = ctx_.parsed;
    if (ctx_.sources.empty()) {
      ctx_.sources.push_back({file, 1, static_cast<int>(p.first_col.size())});
      m = std::move(p);
      return;
    }
    const int offset = static_cast<int>(m.first_col.size());
    ctx_.sources.push_back({file, offset + 1, static_cast<int>(p.first_col.size())});
    m.first_col.insert(m.first_col.end(), p.first_col.begin(), p.first_col.end());
    const int pipelines = static_cast<int>(m.pipelines.size());
    for (auto& pl : p.pipelines) {
      if (pl.line > 0) pl.line += offset;
      m.pipelines.push_back(pl);
    }
    if (p.pipelines.empty())
      m.pipelines.push_back(
          {"(unnamed in " + std::filesystem::path(file).filename().string() + ")", 0});
    // Bores in the first file's unit.
    const double bore_scale = p.bore_inch == m.bore_inch ? 1.0 : (p.bore_inch ? 25.4 : 1 / 25.4);
    for (auto& c : p.comps) {
      for (int* l : {&c.line, &c.centre_line, &c.angle_line, &c.bend_radius_line, &c.flat_line})
        if (*l > 0) *l += offset;
      for (auto& port : c.ports) {
        if (port.line > 0) port.line += offset;
        port.bore *= bore_scale;
      }
      c.pipeline = pipelines + std::max(c.pipeline, 0);
      m.comps.push_back(std::move(c));
    }
    m.warnings.insert(m.warnings.end(), p.warnings.begin(), p.warnings.end());
  }

  // The walk driven back: from its far end to its start. A closed end (cap, blind) is left out.
  void Reverse(RouteChoice& choice) {
    std::vector<Step>& path = choice.path;
    if (path.size() > 1 && path.back().out < 0) {
      choice.length_mm -= ctx_.StepLength(path.back());
      path.pop_back();
    }
    std::reverse(path.begin(), path.end());
    for (Step& st : path) std::swap(st.in, st.out);
  }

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
      ctx_.warnings.push_back({ctx_.FileOf(pl[0].line), ctx_.At(pl[0].line), "PIPELINE-REFERENCE",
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
    // Components taken out of the line (--open): their neighbours' ends become open ends.
    for (const Opening& o : ctx_.opt.opened) {
      const std::string want = o.file.empty() ? ctx_.file : o.file;
      auto same_file = [&](const std::string& f) {
        return f == want ||
               std::filesystem::path(f).filename() == std::filesystem::path(want).filename();
      };
      auto it = std::find_if(ctx_.selected.begin(), ctx_.selected.end(), [&](int ci) {
        const Component& c = ctx_.C(ci);
        return ctx_.LocalLine(c.line) == o.line && same_file(ctx_.FileOf(c.line)) &&
               c.role != Role::kOlet;
      });
      if (it == ctx_.selected.end())
        throw OptionError("open", (o.file.empty() ? "" : o.file + ":") + std::to_string(o.line) +
                                      " is not the line of a piping component's record in " + want +
                                      " (allowed: the line of a PIPE, FLANGE, VALVE, "
                                      "ELBOW, TEE, ... record of pipeline \"" +
                                      ctx_.pipeline_name + "\")");
      ctx_.selected.erase(it);
    }
    if (ctx_.selected.empty())
      throw InputError(ctx_.FileOf(pl.empty() ? 0 : pl[std::max(chosen, 0)].line),
                       ctx_.At(pl.empty() ? 0 : pl[std::max(chosen, 0)].line), "PIPELINE-REFERENCE",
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
        ctx_.warnings.push_back({ctx_.FileOf(c.centre_line), ctx_.At(c.centre_line), c.keyword,
                                 "its legs from the CENTRE-POINT differ (" + Num(la, 2) + " and " +
                                     Num(lb, 2) + " mm); the radius uses their mean"});
      if (c.angle && std::abs(*c.angle / 100.0 - deg) > 0.5) {
        const bool included = std::abs(*c.angle / 100.0 - (180 - deg)) <= 0.5;
        ctx_.warnings.push_back(
            {ctx_.FileOf(c.angle_line), ctx_.At(c.angle_line), "ANGLE",
             Num(*c.angle, 0) + " (" + Num(*c.angle / 100.0, 2) + "°) disagrees with the " +
                 c.keyword + " at line " + ctx_.LineName(c.line) +
                 ": its END-POINT/CENTRE-POINT geometry gives a " + Num(deg, 2) + "° turn (R " +
                 Num(R, 2) + " mm)" +
                 (included ? "; " + Num(*c.angle / 100.0, 2) +
                                 "° is the angle between its legs (180° - the turn)"
                           : "") +
                 "; the geometry is used"});
      }
      if (c.bend_radius && std::abs(*c.bend_radius - R) > std::max(1.0, 0.01 * R))
        ctx_.warnings.push_back(
            {ctx_.FileOf(c.bend_radius_line), ctx_.At(c.bend_radius_line), "BEND-RADIUS",
             Num(*c.bend_radius, 2) + " mm disagrees with the " + c.keyword + " at line " +
                 ctx_.LineName(c.line) + ": its geometry gives R = " + Num(R, 2) + " mm for " +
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
    // Lines as each file numbers them.
    for (const auto& src : ctx_.sources) out.files.push_back(src.file);
    for (auto& p : out.pipelines) p.second = ctx_.LocalLine(p.second);
    out.open_ends = ctx_.ends;
    for (End& e : out.open_ends) {
      e.file = ctx_.FileOf(e.line);
      e.line = ctx_.LocalLine(e.line);
      e.component_line = ctx_.LocalLine(e.component_line);
    }
    out.routes = choice.candidates;
    for (Candidate& c : out.routes) {
      c.start_line = ctx_.LocalLine(c.start_line);
      c.end_line = ctx_.LocalLine(c.end_line);
    }
    for (int ci : ctx_.selected) {
      const Component& c = ctx_.C(ci);
      if (c.role != Role::kJunction) continue;
      Junction j{ctx_.LocalLine(c.line), c.keyword, {}, on.count(ci) > 0};
      for (const auto& p : c.ports) j.ports.push_back(p.name);
      out.junctions.push_back(j);
    }
    // The plant's components, and where the route passes through each.
    std::map<int, int> plant_index;
    for (int ci : ctx_.selected) {
      const Component& c = ctx_.C(ci);
      if (c.collapsed || (c.role == Role::kOlet && c.end_count == 0)) continue;
      double len = 0;
      if (c.ports.size() >= 2) len = ctx_.StepLength({ci, 0, 1});
      plant_index[ci] = static_cast<int>(out.plant.size());
      out.plant.push_back({ctx_.FileOf(c.line), ctx_.LocalLine(c.line), c.keyword, len,
                           c.ports.empty() ? 0.0 : ctx_.bores->BoreMm(c.ports[0].bore),
                           CentreLines(c)});
    }
    const int start_global = ctx_.C(path.front().comp).line;
    const int end_global = ctx_.C(path.back().comp).line;
    out.start_line = ctx_.LocalLine(start_global);
    out.end_line = ctx_.LocalLine(end_global);
    out.route_length_estimate_mm = choice.length_mm;
    if (e.route.empty())
      throw InputError(ctx_.FileOf(start_global), ctx_.At(start_global), "route",
                       "the route has no length");

    const std::string stem = std::filesystem::path(ctx_.file).filename().string();
    network::NetworkSpec& spec = out.spec;
    spec.file = ctx_.file;
    spec.format = "pcf";
    spec.name = ctx_.pipeline_name + " (" + stem + ")";
    spec.description = "Imported from the PCF file " + stem + ", pipeline " + ctx_.pipeline_name +
                       ": the route from the " + ctx_.C(path.front().comp).keyword + " at line " +
                       ctx_.LineName(start_global) + " to the " + ctx_.C(path.back().comp).keyword +
                       " at line " + ctx_.LineName(end_global) + " (" +
                       std::to_string(out.route_components) + " of " +
                       std::to_string(out.components) + " components" +
                       (e.end_closed ? ", ending closed" : "") + ").";
    const SourceLoc start_loc = ctx_.At(start_global);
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
          {ctx_.FileOf(out.max_deviation_line), ctx_.At(out.max_deviation_line), "route",
           "the route passes " + Num(out.max_deviation_mm, 2) +
               " mm from this end point of the file (the largest deviation; see the "
               "warnings above for why)"});
    out.max_deviation_line = ctx_.LocalLine(out.max_deviation_line);
    // Where the route passes through each component: the walk's lengths, scaled to the route's.
    double walked = 0;
    for (const auto& st : path) walked += ctx_.StepLength(st);
    const double scale = walked > 0 ? route.length() / walked : 1.0;
    double at = 0;
    for (const auto& st : path) {
      const double len = ctx_.StepLength(st) * scale;
      if (auto it = plant_index.find(st.comp); it != plant_index.end())
        out.route_path.push_back({it->second, at, at + len});
      at += len;
    }
    out.network = std::move(net);
    return out;
  }

  Context ctx_;
};

}  // namespace

Import ImportPcf(const std::string& text, const std::string& file, const Options& options) {
  return ImportPcf(std::vector<Source>{{file, text}}, options);
}

Import ImportPcf(const std::vector<Source>& sources, const Options& options) {
  if (sources.empty()) throw std::logic_error("ImportPcf: no sources");
  return Importer(sources.front().file, options).Run(sources);
}

network::Network LoadNetworkFile(const std::string& path, const Options& options,
                                 std::optional<Import>* import) {
  const std::string text = files::ReadInputFile(path, "network file", limits::kMaxNetworkBytes);
  const std::string ext = text::LowerExtension(path);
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
