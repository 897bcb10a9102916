// The charts of a network (docs/formats.md, "Pictures"): compression envelopes and margins along
// s, track speeds and slip against time for each drive, and the orientation sweeps. They draw the
// results of the scene; nothing here computes physics.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/errors.h"
#include "core/format.h"
#include "core/ids.h"
#include "render/chart.h"
#include "render/render.h"
#include "verdicts/verdicts.h"

namespace pipeclimb::render {

void WriteNetworkCharts(const Scene& sc, const RenderOptions& opt, RenderOutputs* out_ptr) {
  namespace fs = std::filesystem;
  RenderOutputs& out = *out_ptr;
  const network::Route& route = *sc.route;
  const robot::Robot& robot = *sc.robot;
  const kinematics::Timeline& tl = sc.timeline;
  const fs::path dir(opt.out_dir);
  fs::create_directory(dir / "charts");
  std::vector<Band> bands;
  for (const auto& g : route.fittings())
    bands.push_back({g.s0, g.s1,
                     std::to_string(g.index) + " " +
                         std::string(network::ToString(route.network().fittings[g.index].type()))});
  // Compression envelopes along s.
  const mechanics::OrientationEnvelope& env = sc.envelope;
  ChartSpec comp;
  comp.title =
      "Module compression along the route, mu = " + std::to_string(static_cast<int>(opt.mu_deg)) +
      " deg";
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
  // The limit the stroke check judges against, as a dashed line across the route.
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
  comp.series.push_back(limit_line(
      "stroke limit c_max = " + format::Fixed(robot.stroke_mm, 1) + " mm", robot.stroke_mm));
  std::vector<std::pair<std::string, ChartSpec>> charts;
  charts.push_back({"compression", comp});
  // Track speeds and slip vs time for every drive layout (Fig. 10 for any route).
  std::vector<Band> tbands;
  for (const auto& g : route.fittings()) {
    double a = std::clamp((g.s0 - tl.start_s_mm) / tl.body_speed_mm_s, 0.0, tl.traverse_time_s);
    double b = std::clamp((g.s1 - tl.start_s_mm) / tl.body_speed_mm_s, 0.0, tl.traverse_time_s);
    tbands.push_back({a, b, std::to_string(g.index)});
  }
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
  // Verdict margins along the route (mm), the least over the modules at each station.
  ChartSpec margins;
  margins.title = "Clearance margins along the route, mu = " + mu_txt + " deg (below 0 fails)";
  margins.x_label = "body centre s (mm)";
  margins.y_label = "margin (mm)";
  margins.bands = bands;
  {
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
  }
  charts.push_back({"margins", margins});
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
  for (auto& [name, spec] : charts) {
    WriteChartPng(spec, (dir / "charts" / (name + ".png")).string());
    out.files.push_back("charts/" + name + ".png");
    ChartSpec big = spec;
    big.width *= 2;
    big.height *= 2;
    WriteChartPng(big, (dir / "charts" / "print" / (name + ".png")).string());
    out.files.push_back("charts/print/" + name + ".png");
  }
}

}  // namespace pipeclimb::render
