// The paper's network: its published numbers (centreline, body speed, traverse time, Table I,
// preload and the bend compressions) beside the ones the study computes, with the reason for
// each difference.
#include <algorithm>
#include <cmath>

#include "multibody/multibody.h"
#include "report/internal.h"

namespace pipeclimb::report::detail {

using kainjow::mustache::data;
using kainjow::mustache::list;

data PaperComparison(study::Study& study) {
  const network::Route& route = study.route();
  const kinematics::Timeline& tl = study.timeline();
  list rows;
  auto add = [&](const std::string& what, const std::string& p, const std::string& o,
                 const std::string& d, const std::string& why) {
    data r;
    r.set("what", what);
    r.set("paper", p);
    r.set("ours", o);
    r.set("diff", d);
    r.set("why", why);
    rows.push_back(r);
  };
  add("centreline D_pipe", "3023.49 mm", F(route.length(), 2) + " mm",
      F(route.length() - 3023.49, 2) + " mm", "the paper took π = 3.14");
  add("body speed", "50.24 mm/s", F(tl.body_speed_mm_s, 2) + " mm/s",
      F(tl.body_speed_mm_s - 50.24, 2) + " mm/s", "π = 3.14 in (P 8)");
  add("traverse time", "60 s", F(tl.traverse_time_s, 2) + " s",
      F(tl.traverse_time_s - 60, 2) + " s",
      "the paper divides 3016.49 mm, neither D_pipe nor D_R, by 50.24 mm/s; our D_R = " +
          F(tl.end_s_mm - tl.start_s_mm, 2) + " mm at " + F(tl.body_speed_mm_s, 2) + " mm/s is " +
          F(tl.traverse_time_s, 2) + " s");
  const double paper_speed[3][3] = {
      {33.69, 58.51, 58.51}, {35.90, 64.57, 50.24}, {41.96, 66.78, 41.96}};
  const std::vector<double> mus = {0, 30, 60};
  const records::Paths& paths = study.Paths(mus);
  for (int k = 0; k < 3; ++k) {
    const auto& t = paths.orientations[k].fittings[1].tracks;
    add("Table I speeds A / B / C, μ = " + F(mus[k], 0) + "°",
        F(paper_speed[k][0], 2) + " / " + F(paper_speed[k][1], 2) + " / " + F(paper_speed[k][2], 2),
        F(t[0].speed_mm_s, 2) + " / " + F(t[1].speed_mm_s, 2) + " / " + F(t[2].speed_mm_s, 2),
        F(100 * (t[0].speed_mm_s / paper_speed[k][0] - 1), 2) + " %",
        "the paper's speeds use π = 3.14 (× π/3.14 = +0.05 %)");
  }
  // Compressions from the suspension model: the middle of the first straight, and the middles
  // of the two bends at the paper's three orientations.
  const auto& g0 = route.fittings()[0];
  const double preload =
      study.Poses(0, {0.5 * (g0.s0 + g0.s1)}).poses.front().modules[0].MaxCompression();
  double lo = 1e9, hi = -1e9;
  for (int fit : {1, 3})
    for (double mu : mus) {
      const auto& g = route.fittings()[fit];
      const mechanics::PoseState p = study.Poses(mu, {0.5 * (g.s0 + g.s1)}).poses.front();
      for (const auto& m : p.modules) {
        lo = std::min(lo, m.MaxCompression() - preload);
        hi = std::max(hi, m.MaxCompression() - preload);
      }
    }
  add("preload in the vertical straight", "1.25 mm", F(preload, 2) + " mm",
      F(preload - 1.25, 2) + " mm", "the free radius is chosen from it (138.0 + 1.25 mm)");
  add("compression increase in the bends", "+1.5 mm", "+" + F(lo, 2) + " to +" + F(hi, 2) + " mm",
      F(lo - 1.5, 2) + " to " + F(hi - 1.5, 2) + " mm",
      "rigid bars on a straight chord (ours) against the paper's independent roller wheels (MSC "
      "Adams); middles of both bends, μ 0, 30, 60");
  // Bend track speeds: Table I, the paper's MSC Adams averages, and both engines (the mean over
  // the elbow's core, docs/model.md §5 "Bends"; the multibody engine, §9).
  const double adams[3][3] = {{33.62, 58.7, 57.8}, {37.3, 63.8, 50.3}, {40.2, 68.5, 41.3}};
  auto speeds = [](const double* u) {
    return F(u[0], 2) + " / " + F(u[1], 2) + " / " + F(u[2], 2);
  };
  auto worst = [&](const double* u, const double* ref) {
    double w = 0;
    for (int i = 0; i < 3; ++i)
      if (std::abs(u[i] / ref[i] - 1) > std::abs(w)) w = u[i] / ref[i] - 1;
    return F(100 * w, 1) + " %";
  };
  for (int k = 0; k < 3; ++k) {
    const auto& t = paths.orientations[k].fittings[1].tracks;
    const double table[3] = {t[0].speed_mm_s, t[1].speed_mm_s, t[2].speed_mm_s};
    dynamics::SimOptions so;
    so.record = false;
    const dynamics::SimSummary& red = study.Simulate(mus[k], so).summary;
    // The comparison is the elbow's: the multibody run ends where the elbow does.
    so.stop_s_mm = route.fittings()[1].s1;
    so.stop_reason = "the end of the elbow (the paper section compares the elbow)";
    std::string ours = "Table I " + speeds(table);
    std::string diff = "Table I " + worst(table, adams[k]);
    if (!red.bends.empty() && red.bends[0].covered) {
      ours += " · reduced " + speeds(red.bends[0].mean_u_mm_s.data());
      diff += ", reduced " + worst(red.bends[0].mean_u_mm_s.data(), adams[k]);
    }
    if (multibody::Available()) {
      // Like for like: the engine's rollers roll freely across (no friction across the tracks),
      // the reduced model's assumption; with it on the engine's robot wedges at mu 0 and 30
      // (README, "An independent check").
      multibody::EngineOptions like;
      like.lateral_friction = false;
      const dynamics::SimSummary& mb = study.SimulateMultibody(mus[k], so, like).summary;
      if (!mb.bends.empty() && mb.bends[0].covered) {
        ours += " · multibody " + speeds(mb.bends[0].mean_u_mm_s.data());
        diff += ", multibody " + worst(mb.bends[0].mean_u_mm_s.data(), adams[k]);
      } else {
        const bool before = mb.bends.empty() || mb.stop_s_mm < mb.bends[0].s0_mm;
        ours += " · multibody: stalls at s = " + F(mb.stop_s_mm, 0) + " mm, " +
                (before ? "before the elbow's core" : "in the elbow");
      }
    } else {
      ours += " · multibody: not built";
    }
    add("elbow track speeds A / B / C, μ = " + F(mus[k], 0) + "° (Adams)", speeds(adams[k]), ours,
        diff,
        "Adams: the paper's averages (its own error to Table I is up to 3.8 %, and not mirror "
        "symmetric); multibody: Bullet, its rollers rolling freely across the tracks as the "
        "reduced model's poses assume (with Coulomb friction across, the rigid bars scrub "
        "sideways in a bend and wedge at μ 0 and 30: README, \"An independent check\")");
  }
  data paper;
  paper.set("rows", rows);
  return paper;
}

}  // namespace pipeclimb::report::detail
