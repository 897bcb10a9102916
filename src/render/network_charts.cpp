// The charts of a network (docs/formats.md, "Pictures"): compression envelopes and margins along
// s, track speeds and slip against time for each drive, and the orientation sweeps. They draw the
// results of the scene; nothing here computes physics.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "core/errors.h"
#include "core/format.h"
#include "core/ids.h"
#include "render/chart.h"
#include "render/render.h"
#include "verdicts/verdicts.h"

namespace pipeclimb::render {

MarginAlong SmallestMargins(const network::Route& route, const robot::Robot& robot,
                            const mechanics::OrientationEnvelope& env) {
  MarginAlong m;
  for (const auto& p : env.poses) {
    const verdicts::PoseMargins pm =
        verdicts::Margins(route, robot, p, std::numeric_limits<double>::infinity());
    double v = std::numeric_limits<double>::infinity();
    std::string limit;
    for (int c = 0; c < verdicts::kCheckCount; ++c) {
      const auto kind = static_cast<verdicts::CheckKind>(c);
      const double scale = verdicts::MarginScale(robot, kind);
      if (scale <= 0 || !std::isfinite(pm[kind]) || pm[kind] / scale >= v) continue;
      v = pm[kind] / scale;
      limit = std::string(verdicts::ToString(kind));
    }
    if (const auto f = pm.Failure(); f && !(v < 0)) {  // a check without a scale fails here
      v = -1;
      limit = std::string(verdicts::ToString(*f));
    }
    if (!std::isfinite(v)) continue;
    m.s.push_back(p.s);
    m.v.push_back(v);
    m.limit.push_back(limit);
  }
  return m;
}

void WriteNetworkCharts(const Scene& sc, const RenderOptions& opt, RenderOutputs* out_ptr) {
  namespace fs = std::filesystem;
  RenderOutputs& out = *out_ptr;
  const network::Route& route = *sc.route;
  const robot::Robot& robot = *sc.robot;
  const kinematics::Timeline& tl = sc.timeline;
  const fs::path dir(opt.out_dir);
  fs::create_directory(dir / "charts");
  // Fitting spans, named by index and type where that fits and by index where not.
  std::vector<Band> bands, tbands;
  for (const auto& g : route.fittings()) {
    const std::string label =
        std::to_string(g.index) + " " +
        std::string(network::ToString(route.network().fittings[g.index].type()));
    bands.push_back({g.s0, g.s1, label, std::to_string(g.index)});
    const double a =
        std::clamp((g.s0 - tl.start_s_mm) / tl.body_speed_mm_s, 0.0, tl.traverse_time_s);
    const double b =
        std::clamp((g.s1 - tl.start_s_mm) / tl.body_speed_mm_s, 0.0, tl.traverse_time_s);
    tbands.push_back({a, b, label, std::to_string(g.index)});
  }
  std::vector<std::pair<std::string, StripSpec>> strips;
  std::vector<std::pair<std::string, ChartSpec>> charts;
  // The charts along s at one roll: compression envelopes with the stroke limit, margins with
  // the 0 line, and the route strip of the smallest normalised margin.
  auto along_s = [&](const mechanics::OrientationEnvelope& env, double mu, const std::string& why,
                     const std::string& suffix, std::optional<double> stop_s,
                     const std::string& stop_label) {
    const std::string at =
        "mu = " + format::Fixed(mu, std::abs(mu - std::round(mu)) < 1e-9 ? 0 : 1) + " deg" +
        (why.empty() ? "" : " (" + why + ")");
    // A limit as a dashed line across the route.
    auto limit_line = [&](const std::string& name, double y) {
      Series l;
      l.name = name;
      l.rgb = {110, 119, 129};  // grey, dashed: a limit, not a result
      l.dashed = true;
      const double s0 = env.poses.empty() ? tl.start_s_mm : env.poses.front().s;
      const double s1 = env.poses.empty() ? tl.end_s_mm : env.poses.back().s;
      // Points every 1/240 of the span: the chart dashes a series by its segments.
      for (int k = 0; k <= 240; ++k) {
        l.x.push_back(s0 + (s1 - s0) * k / 240);
        l.y.push_back(y);
      }
      return l;
    };
    ChartSpec comp;
    comp.title = "Module compression along the route, " + at;
    comp.x_label = "body centre s (mm)";
    comp.y_label = "compression (mm)";
    comp.bands = bands;
    for (int i = 0; i < 3; ++i) {
      Series sr;
      sr.name = std::string("module ") + TrackLetter(i) + " (front/rear band)";
      sr.rgb = TrackColor(i);
      for (const auto& p : env.poses) {
        sr.x.push_back(p.s);
        sr.y.push_back(p.modules[i].MaxCompression());
        sr.y_low.push_back(std::min(p.modules[i].c_front, p.modules[i].c_rear));
      }
      comp.series.push_back(sr);
    }
    comp.series.push_back(limit_line(
        "stroke limit c_max = " + format::Fixed(robot.stroke_mm, 1) + " mm", robot.stroke_mm));
    charts.push_back({"compression" + suffix, comp});
    // Verdict margins along the route (mm), the least over the modules at each station.
    ChartSpec margins;
    margins.title = "Clearance margins along the route, " + at;
    margins.x_label = "body centre s (mm)";
    margins.y_label = "margin (mm)";
    margins.bands = bands;
    Series fit, stroke, chassis;
    fit.name = "fit (bore within reach)";
    stroke.name = "stroke (" + format::Fixed(robot.stroke_mm, 0) + " mm less compression)";
    chassis.name = "chassis clearance";
    fit.rgb = NeutralColor(0);
    stroke.rgb = NeutralColor(1);
    chassis.rgb = NeutralColor(2);
    // The margins as the verdicts compute them (one formula each).
    for (const auto& p : env.poses) {
      double least_stroke = std::numeric_limits<double>::infinity();
      for (const auto& m : p.modules)
        least_stroke = std::min(least_stroke, verdicts::StrokeMargin(robot, m));
      fit.x.push_back(p.s);
      fit.y.push_back(verdicts::FitMargin(robot, route.At(p.s).bore_radius));
      stroke.x.push_back(p.s);
      stroke.y.push_back(least_stroke);
      chassis.x.push_back(p.s);
      chassis.y.push_back(verdicts::ChassisMargin(robot, p));
    }
    margins.series = {fit, stroke, chassis, limit_line("0: fails below", 0.0)};
    charts.push_back({"margins" + suffix, margins});
    // The route strip.
    StripSpec strip;
    strip.title = "Smallest margin along the route (each check's margin over its scale), " + at;
    const MarginAlong m = SmallestMargins(route, robot, env);
    strip.x = m.s;
    strip.v = m.v;
    strip.limit = m.limit;
    strip.bands = bands;
    strip.x0 = tl.start_s_mm;
    strip.x1 = tl.end_s_mm;
    strip.stop_x = stop_s;
    strip.stop_label = stop_label;
    strips.push_back({"margin_strip" + suffix, strip});
  };
  along_s(sc.envelope, opt.mu_deg, "", "",
          sc.stop ? std::optional<double>(sc.stop->s) : std::nullopt, sc.stop_label);
  for (const auto& r : sc.rolls)
    along_s(r.envelope, r.mu_deg, r.why, r.suffix, r.stop_s, r.stop_label);
  // Track speeds and slip vs time for every drive layout (Fig. 10 for any route).
  const std::string mu_txt = std::to_string(static_cast<int>(std::lround(opt.mu_deg)));
  for (const auto& [layout, sim_ptr] : sc.drives) {
    const dynamics::SimResult& sim = *sim_ptr;
    const std::string name(dynamics::ToString(layout));
    ChartSpec speeds;
    speeds.title = "Track speeds, " + name +
                   (layout == dynamics::Layout::kScheduled ? " (for mu 0)" : "") +
                   ", mu = " + mu_txt + " deg";
    speeds.x_label = "time (s)";
    speeds.y_label = "track speed (mm/s)";
    speeds.bands = tbands;
    ChartSpec slip = speeds;
    slip.title = "Slip (track minus ground speed), " + name + ", mu = " + mu_txt + " deg";
    slip.y_label = "slip (mm/s)";
    for (int i = 0; i < 3; ++i) {
      Series a, b;
      a.name = b.name = std::string("track ") + TrackLetter(i);
      a.rgb = b.rgb = TrackColor(i);
      for (const auto& smp : sim.series) {
        a.x.push_back(smp.t_s);
        a.y.push_back(smp.u_mm_s[i]);
        b.x.push_back(smp.t_s);
        b.y.push_back(smp.slip_mm_s[i]);
      }
      speeds.series.push_back(a);
      slip.series.push_back(b);
    }
    charts.push_back({"track_speeds_" + name, speeds});
    charts.push_back({"slip_" + name, slip});
  }
  // Speed ratio in the widest bend and path length vs orientation over one period.
  const int widest = sc.widest_fitting;
  ChartSpec sweep, length;
  sweep.title = "Speed ratio in route[" + std::to_string(widest) + "] (" +
                route.network().fittings[widest].Describe() + ") vs orientation";
  sweep.x_label = "orientation mu (deg)";
  sweep.y_label = "track speed / body speed";
  length.title = "Path length of each track over the route vs orientation";
  length.x_label = "orientation mu (deg)";
  length.y_label = "path length (mm)";
  const std::vector<kinematics::OrientationPaths>& per_mu = sc.sweep;
  PC_DEMAND(per_mu.size() == 121, "the sweep is mu 0..120 at 1°");
  for (int i = 0; i < 3; ++i) {
    Series sr, ln;
    sr.name = ln.name = std::string("track ") + TrackLetter(i);
    sr.rgb = ln.rgb = TrackColor(i);
    for (int mu = 0; mu <= 120; ++mu) {
      sr.x.push_back(mu);
      sr.y.push_back(per_mu[mu].fittings[widest].tracks[i].speed_ratio);
      ln.x.push_back(mu);
      ln.y.push_back(per_mu[mu].total_path_mm[i]);
    }
    sweep.series.push_back(sr);
    length.series.push_back(ln);
  }
  charts.push_back({"speed_ratio_sweep", sweep});
  charts.push_back({"path_length_sweep", length});
  // Each chart at report size and at print size (twice the pixels, same layout).
  fs::create_directory(dir / "charts" / "print");
  auto both_sizes = [&](const std::string& name, auto spec, auto write) {
    write(spec, (dir / "charts" / (name + ".png")).string());
    out.files.push_back("charts/" + name + ".png");
    spec.width *= 2;
    spec.height *= 2;
    write(spec, (dir / "charts" / "print" / (name + ".png")).string());
    out.files.push_back("charts/print/" + name + ".png");
  };
  for (auto& [name, spec] : charts) both_sizes(name, spec, WriteChartPng);
  for (auto& [name, spec] : strips) both_sizes(name, spec, WriteStripPng);
}

}  // namespace pipeclimb::render
