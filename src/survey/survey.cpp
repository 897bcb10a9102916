#include "survey/survey.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#include "core/files.h"
#include "core/format.h"
#include "core/limits.h"
#include "core/parallel.h"
#include "core/units.h"
#include "verdicts/traverse.h"

namespace pipeclimb::survey {
namespace {

using network::Vec3;

std::string What(const std::string& keyword) {
  std::string k = keyword;
  for (char& c : k) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (k == "pipe") return "open pipe";
  if (k.find("valve") != std::string::npos) return "valve";
  if (k.find("flange") != std::string::npos) return "flange";
  return k;
}

// The roll in the reversed route's frame that points module A the same way as roll mu does in
// the forward one (at the same place: forward arc length s is s_back on the reversed route).
double BackRoll(const network::Route& fwd, double s, const network::Route& back, double s_back,
                double mu_deg) {
  const network::Frame f = fwd.At(s).f, g = back.At(s_back).f;
  const double a = units::Rad(mu_deg);
  const Vec3 d = std::cos(a) * f.e1 + std::sin(a) * f.e2;
  double m = units::Deg(std::atan2(d.dot(g.e2), d.dot(g.e1)));
  m = std::fmod(m, 360.0);
  return m < 0 ? m + 360.0 : m;
}

// A body pose in the reversed route's frame g (the forward one f at the same place): the
// offset is the same vector, the axis is reversed (its tilt towards e1 is the reversed axis's
// tilt away from it).
mechanics::BodyDof ToReversed(const mechanics::BodyDof& d, const network::Frame& f,
                              const network::Frame& g) {
  const Vec3 off = d.delta_e1 * f.e1 + d.delta_e2 * f.e2;
  const Vec3 tilt = d.tilt_e1 * f.e1 + d.tilt_e2 * f.e2;
  return {off.dot(g.e1), off.dot(g.e2), -tilt.dot(g.e1), -tilt.dot(g.e2)};
}

std::string Place(const Result& res, const Route& route, double s) {
  for (const auto& rc : route.path)
    if (s >= rc.s0_mm - 1e-6 && s <= rc.s1_mm + 1e-6) {
      const pcf::PlantComponent& c = res.components[rc.component].component;
      return c.keyword + " at " + std::filesystem::path(c.file).filename().string() + ":" +
             std::to_string(c.line);
    }
  return "the route's end";
}

}  // namespace

robot::Robot Reversed(const robot::Robot& robot) {
  robot::Robot r = robot;
  for (auto* v : {&r.roller_offsets_mm, &r.linkage_offsets_mm}) {
    for (double& x : *v) x = -x;
    std::sort(v->begin(), v->end());
  }
  return r;
}

const Drive* Farthest(const Route& route) {
  const Drive* best = nullptr;
  for (const Drive& d : route.drives)
    if (!best || d.reach_mm > best->reach_mm + 1e-9) best = &d;
  return best;
}

Band Bands(const std::vector<double>& mus, const std::vector<bool>& on) {
  Band b;
  for (size_t i = 0; i < mus.size(); ++i) {
    if (!on[i]) continue;
    if (i > 0 && on[i - 1] && !b.empty())
      b.back()[1] = mus[i];
    else
      b.push_back({mus[i], mus[i]});
  }
  return b;
}

Result Survey(const std::vector<std::string>& files, const robot::Robot& robot,
              const Options& options) {
  Result res;
  res.files = files;
  res.robot_name = robot.name;
  res.mus = options.mus;
  res.step_mm = options.step_mm;
  std::vector<pcf::Source> sources;
  for (const auto& f : files) {
    std::string text = files::ReadInputFile(f, "PCF file", limits::kMaxNetworkBytes);
    if (!pcf::LooksLikePcf(text))
      throw InputError(f, {}, "",
                       "survey reads PCF files (a plant's piping component files); a network "
                       "file is one route: check it with `pipeclimb check`");
    sources.push_back({f, std::move(text)});
  }
  pcf::Options po = options.study.pcf;
  if (po.pipeline.empty()) po.pipeline = "all";
  po.plant = true;
  po.start.reset();
  po.branches.clear();
  po.reverse = false;
  // The plant: its components and open ends (the route of this import is not used).
  const pcf::Import plant = pcf::ImportPcf(sources, po);
  std::set<std::string> seen_warnings;
  auto add_warnings = [&](const std::vector<Warning>& ws) {
    for (const auto& w : ws)
      if (seen_warnings.insert(w.ToString()).second) res.warnings.push_back(w);
  };
  add_warnings(plant.network.warnings);
  for (const pcf::Opening& o : po.opened)
    res.opened.push_back((o.file.empty() ? files.front() : o.file) + ":" + std::to_string(o.line));
  for (const auto& c : plant.plant) {
    res.components.push_back({c, false, {}, ""});
    res.total_length_mm += c.length_mm;
  }

  const robot::Robot back_robot = Reversed(robot);
  const size_t nmu = options.mus.size();
  struct Pending {
    std::unique_ptr<study::Study> fwd, back;
  };
  std::vector<Pending> studies;
  for (size_t e = 0; e < plant.open_ends.size(); ++e) {
    LaunchPoint lp;
    lp.end = plant.open_ends[e];
    lp.what = What(lp.end.component);
    const std::string name = lp.end.file + ":" + std::to_string(lp.end.line);
    try {
      pcf::Options o = po;
      o.start = pcf::Start{};
      o.start->open_end = e;
      pcf::Import in = pcf::ImportPcf(sources, o);
      o.reverse = true;
      pcf::Import out = pcf::ImportPcf(sources, o);
      add_warnings(in.network.warnings);
      Route r;
      r.from = static_cast<int>(e);
      r.path = in.route_path;
      auto fwd = std::make_unique<study::Study>(name, std::move(in), robot, options.study);
      auto back = std::make_unique<study::Study>(name, std::move(out), back_robot, options.study);
      fwd->timeline();  // throws when the route is shorter than the robot
      back->timeline();
      r.length_mm = fwd->route().length();
      r.start_s_mm = fwd->timeline().start_s_mm;
      r.end_s_mm = fwd->timeline().end_s_mm;
      const auto& first = fwd->network().fittings.front();
      lp.pipe = first.pipe.nps.empty() ? "ID " + format::Fixed(first.pipe.id_mm, 1) + " mm"
                                       : "NPS " + first.pipe.nps;
      lp.id_mm = 2 * fwd->route().At(0).bore_radius;
      lp.route = static_cast<int>(res.routes.size());
      res.routes.push_back(std::move(r));
      studies.push_back({std::move(fwd), std::move(back)});
    } catch (const InputError& err) {
      lp.why = err.what();
    }
    res.launch_points.push_back(std::move(lp));
  }

  // Each route, in and back out, at every orientation.
  for (size_t k = 0; k < res.routes.size(); ++k) {
    Route& r = res.routes[k];
    study::Study& fwd = *studies[k].fwd;
    study::Study& back = *studies[k].back;
    // The far end: another launch point when it is open.
    const Vec3 end_p = fwd.route().At(fwd.route().length()).p;
    double best = std::max(1.0, 0.25 * res.launch_points[r.from].id_mm);
    for (size_t e = 0; e < res.launch_points.size(); ++e) {
      const double d = (res.launch_points[e].end.point_mm - end_p).norm();
      if (static_cast<int>(e) != r.from && d < best) {
        best = d;
        r.to = static_cast<int>(e);
      }
    }
    const auto& cand = fwd.pcf_import()->routes.front();
    const pcf::PlantComponent& last = res.components[r.path.back().component].component;
    if (r.to >= 0)
      r.ends = "at the open end of launch point L" + std::to_string(r.to + 1);
    else if (cand.ends == "at an end")
      r.ends = "closed: " + last.keyword + " at line " + std::to_string(last.line);
    else
      r.ends = cand.ends;

    const verdicts::CheckResult& check = fwd.Check(options.mus, options.step_mm, options.threads);
    r.pass_band_deg = check.pass_band_deg;
    r.recommended_mu_deg = check.recommended_mu_deg;
    r.poses += check.poses;
    r.drives.resize(nmu);
    const network::Route& fr = fwd.route();
    const network::Route& br = back.route();
    const double lr = br.length();
    const mechanics::PoseSolver& solver = back.solver();
    const double back_start = back.timeline().start_s_mm;
    std::vector<int> poses(nmu, 0);
    ParallelFor(nmu, options.threads, [&](size_t i) {
      const verdicts::Orientation& o = check.orientations[i];
      Drive& d = r.drives[i];
      d.mu_deg = o.mu_deg;
      d.reach_mm = o.reach_mm;
      d.stop_mm = fr.At(o.reach_mm).p;
      d.complete = o.complete;
      d.first_failure = o.first_failure;
      if (!o.complete && o.reach_mm <= r.start_s_mm + verdicts::kLocateMm) {
        // It cannot start: it never goes in.
        d.retrievable = true;
        d.back_reach_mm = r.start_s_mm;
        return;
      }
      // From the last pose that held (just before the first failing one) back to the start.
      // The pose the robot is in where it stopped, in the reversed route's frame: the first
      // guess of the drive back, so that it follows the equilibrium the robot is on.
      std::optional<mechanics::BodyDof> guess;
      if (o.failure_dof)
        guess = ToReversed(*o.failure_dof, fr.At(o.reach_mm).f,
                           br.At(std::max(lr - o.reach_mm, back_start)).f);
      // Where the stop is at an edge (a roller at a rim) the first pose of the drive back may
      // not be found there: then it starts 1 mm, then 5 mm further back, at poses the robot held
      // on its way in (docs/model.md §10).
      const double stop = o.complete ? o.reach_mm : o.reach_mm - 2 * verdicts::kLocateMm;
      verdicts::Traversal t;
      for (double back_off : {0.0, 1.0, 5.0}) {
        const double from = std::max(stop - back_off, r.start_s_mm);
        const double from_back = std::max(lr - from, back_start);
        d.back_mu_deg = BackRoll(fr, from, br, from_back, o.mu_deg);
        t = verdicts::Traverse(br, back_robot, solver, d.back_mu_deg, options.step_mm, true,
                               from_back, guess ? &*guess : nullptr);
        poses[i] += t.poses;
        if (t.complete || t.reach_s > from_back + 1.0 || o.complete) break;
      }
      d.retrievable = t.complete;
      d.back_reach_mm = t.complete ? r.start_s_mm : lr - t.reach_s;
      if (!t.complete) {
        const verdicts::Orientation bo = verdicts::Summarise(br, back_robot, t);
        if (bo.first_failure) {
          verdicts::Verdict v = *bo.first_failure;
          v.mu_deg = o.mu_deg;
          v.s_mm = lr - v.s_mm;
          // The reversed robot's module k is the forward one's (3 - k) mod 3 (the roll's sense
          // flips with the direction of travel).
          if (v.module > 0) {
            v.module = 3 - v.module;
            // The sentence names the reversed robot's modules: B and C exchange.
            for (auto [a, b] : {std::pair{"module B", "module \x01"},
                                {"module C", "module B"},
                                {"module \x01", "module C"}})
              for (size_t at = 0; (at = v.message.find(a, at)) != std::string::npos;)
                v.message.replace(at, std::strlen(a), b), at += std::strlen(b);
          }
          const network::Pose p = fr.At(v.s_mm);
          v.index = p.fitting;
          v.type = std::string(network::ToString(fr.network().fittings[p.fitting].type()));
          d.back_failure = v;
        }
      }
      d.returns = d.retrievable || (o.complete && r.to >= 0);
    });
    for (int p : poses) r.poses += p;
    res.poses += r.poses;
    std::vector<bool> rt(nmu);
    for (size_t i = 0; i < nmu; ++i) rt[i] = r.drives[i].complete && r.drives[i].returns;
    r.round_trip_band_deg = Bands(options.mus, rt);
  }

  // Coverage: a component is inspected from a launch point at a roll when the robot's front gets
  // through it and the robot comes out again (there and back).
  const double half = 0.5 * robot.robot_length_mm;
  std::vector<std::vector<std::vector<bool>>> seen(res.components.size());
  for (auto& v : seen) v.assign(res.launch_points.size(), std::vector<bool>(nmu, false));
  // sets[k][i]: the components route k covers at orientation i.
  std::vector<std::vector<std::vector<int>>> sets(res.routes.size());
  for (size_t k = 0; k < res.routes.size(); ++k) {
    const Route& r = res.routes[k];
    sets[k].resize(nmu);
    for (size_t i = 0; i < nmu; ++i) {
      const Drive& d = r.drives[i];
      if (!d.returns) continue;
      const double front = d.complete ? r.length_mm : d.reach_mm + half;
      for (const auto& rc : r.path)
        if (rc.s1_mm <= front + 1e-6) {
          seen[rc.component][r.from][i] = true;
          sets[k][i].push_back(rc.component);
        }
    }
  }
  for (size_t c = 0; c < res.components.size(); ++c) {
    Cover& cv = res.components[c];
    for (size_t e = 0; e < res.launch_points.size(); ++e) {
      Band b = Bands(options.mus, seen[c][e]);
      if (!b.empty()) cv.from.push_back({static_cast<int>(e), std::move(b)});
    }
    cv.covered = !cv.from.empty();
    if (cv.covered) {
      ++res.components_covered;
      res.covered_length_mm += cv.component.length_mm;
      continue;
    }
    // What blocks it: on each route through it, the drive that gets nearest.
    std::string why;
    for (const Route& r : res.routes) {
      const pcf::RouteComponent* on = nullptr;
      for (const auto& rc : r.path)
        if (rc.component == static_cast<int>(c)) on = &rc;
      if (!on) continue;
      const Drive* nearest = nullptr;
      for (const Drive& d : r.drives)
        if (!nearest || d.reach_mm > nearest->reach_mm + 1e-9) nearest = &d;
      if (!nearest) continue;
      std::string from = "from L" + std::to_string(r.from + 1) + ": ";
      const bool not_in = nearest->reach_mm <= r.start_s_mm + verdicts::kLocateMm;
      if (nearest->first_failure && (not_in || nearest->reach_mm + half < on->s1_mm)) {
        const verdicts::Verdict& f = *nearest->first_failure;
        why += (why.empty() ? "" : "; ") + from + std::string(f.name()) + " fails at " +
               Place(res, r, f.s_mm) + " (s " + format::Fixed(f.s_mm, 0) + " mm, best roll " +
               format::Fixed(nearest->mu_deg, 1) + "°)";
      } else {
        // Reached, but the robot does not come back from there at any roll that reaches it.
        const Drive* back = nullptr;
        for (const Drive& d : r.drives)
          if (d.back_failure && (d.complete || d.reach_mm + half >= on->s1_mm)) back = &d;
        if (back)
          why += (why.empty() ? "" : "; ") + from +
                 "reached but not retrievable: " + std::string(back->back_failure->name()) +
                 " fails driving back at " + Place(res, r, back->back_failure->s_mm) + " (roll " +
                 format::Fixed(back->mu_deg, 1) + "°)";
        else
          why += (why.empty() ? "" : "; ") + from +
                 "reached only at rolls from which the robot does not come back";
      }
    }
    cv.blocked_by = why.empty() ? "on no route from a launch point: reachable only through a "
                                  "branch turn at a tee (the robot goes along a tee's run)"
                                : why;
  }

  // Greedy set cover: each pick the launch point and roll that adds the most uncovered length
  // (within ln(n) + 1 of the fewest picks; docs/model.md §10).
  std::vector<char> got(res.components.size(), 0);
  double covered = 0;
  while (true) {
    double best_add = 1e-6;
    int bk = -1, bi = -1;
    for (size_t k = 0; k < res.routes.size(); ++k) {
      const Route& r = res.routes[k];
      for (size_t i = 0; i < nmu; ++i) {
        double add = 0;
        for (int c : sets[k][i])
          if (!got[c]) add += res.components[c].component.length_mm;
        // Ties: the route's recommended roll (check's largest margin), else the first.
        const bool preferred = r.recommended_mu_deg && *r.recommended_mu_deg == r.drives[i].mu_deg;
        if (add > best_add + 1e-6 ||
            (preferred && bk == static_cast<int>(k) && std::abs(add - best_add) <= 1e-6)) {
          best_add = add;
          bk = static_cast<int>(k);
          bi = static_cast<int>(i);
        }
      }
    }
    if (bk < 0) break;
    for (int c : sets[bk][bi]) got[c] = 1;
    covered += best_add;
    res.recommended.push_back({res.routes[bk].from, res.routes[bk].drives[bi].mu_deg, best_add,
                               res.total_length_mm > 0 ? covered / res.total_length_mm : 0});
  }
  return res;
}

}  // namespace pipeclimb::survey
