#include "analysis/envelope.h"

#include <exception>
#include <functional>
#include <thread>

#include "kinematics/paths.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace pipeclimb::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string F(double v, int d = 2) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(d);
  os << (std::abs(v) < 0.5 * std::pow(10.0, -d) ? 0.0 : v);
  return os.str();
}

char Id(int i) { return static_cast<char>('A' + i); }

}  // namespace

std::string_view ToString(Status s) {
  switch (s) {
    case Status::kPass: return "pass";
    case Status::kWarn: return "warn";
    case Status::kFail: return "fail";
  }
  return "?";
}

std::vector<double> Stations(const network::Route& route, const robot::Robot& robot, double step) {
  const kinematics::Timeline tl = kinematics::MakeTimeline(route, robot);
  const double a = tl.start_s_mm, b = tl.end_s_mm;
  std::vector<double> s;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a) / step - 1e-9)));
  for (int k = 0; k <= n; ++k) s.push_back(std::min(b, a + k * step));
  for (const auto& g : route.fittings())
    for (double x : {g.s0, g.s1})
      if (x > a && x < b) s.push_back(x);
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end(), [](double x, double y) { return std::abs(x - y) < 1e-9; }),
          s.end());
  return s;
}

namespace {
// Continuation: the pose at s starts from the body offset extrapolated from the last two.
PoseState SolveNext(const PoseSolver& solver, double s, double mu_deg, const PoseState* last,
                    const PoseState* before) {
  double g1 = 0, g2 = 0;
  if (last && before && last->balanced && before->balanced && last->s > before->s) {
    double w = (s - last->s) / (last->s - before->s);
    g1 = last->delta_e1 + w * (last->delta_e1 - before->delta_e1);
    g2 = last->delta_e2 + w * (last->delta_e2 - before->delta_e2);
  } else if (last && last->balanced) {
    g1 = last->delta_e1;
    g2 = last->delta_e2;
  }
  return solver.Solve(s, mu_deg, g1, g2);
}
}  // namespace

void ForEachPose(const PoseSolver& solver, const std::vector<double>& stations, double mu_deg,
                 const std::function<void(const PoseState&)>& visit) {
  PoseState last, before;
  size_t n = 0;
  for (double s : stations) {
    PoseState p = SolveNext(solver, s, mu_deg, n >= 1 ? &last : nullptr, n >= 2 ? &before : nullptr);
    visit(p);
    before = std::move(last);
    last = std::move(p);
    ++n;
  }
}

OrientationEnvelope ComputeEnvelope(const PoseSolver& solver, const std::vector<double>& stations,
                                    double mu_deg) {
  OrientationEnvelope env;
  env.mu_deg = mu_deg;
  env.poses.reserve(stations.size());
  ForEachPose(solver, stations, mu_deg, [&](const PoseState& p) { env.poses.push_back(p); });
  return env;
}

TractionCapacity Capacity(const robot::Robot& robot, const PoseState& pose, int z) {
  const double mu = robot.friction_coefficient;
  const auto& m = pose.modules;
  TractionCapacity c;
  double nmin = std::min({m[0].normal_n, m[1].normal_n, m[2].normal_n});
  c.ood3 = 3 * mu * nmin;
  c.cascade = 4 * std::min({0.5 * mu * m[z].normal_n, mu * m[(z + 1) % 3].normal_n,
                            mu * m[(z + 2) % 3].normal_n});
  c.locked = mu * (m[0].normal_n + m[1].normal_n + m[2].normal_n);
  return c;
}

std::vector<Verdict> Verdicts(const network::Route& route, const robot::Robot& robot,
                              const OrientationEnvelope& env) {
  const auto& net = route.network();
  auto make = [&](const char* name, const char* unit) {
    Verdict v;
    v.name = name;
    v.unit = unit;
    v.mu_deg = env.mu_deg;
    v.margin = kInf;
    return v;
  };
  Verdict fit = make("fit", "mm"), stroke = make("stroke", "mm"), tilt = make("tilt", "deg"),
          contact = make("contact", "rollers"), chassis = make("chassis", "mm"),
          traction = make("traction", "N"), branch = make("branch", "turns");
  // Records a new worst place; the message is only formatted then.
  auto at = [&](Verdict& v, double margin, int module, const PoseState& p, auto&& msg) {
    if (margin >= v.margin) return;
    v.margin = margin;
    v.module = module;
    v.index = p.fitting;
    v.type = std::string(network::ToString(net.fittings[p.fitting].type));
    v.s_mm = p.s;
    v.message = msg();
  };
  const double lo = robot.free_radius_mm - robot.stroke_mm, hi = robot.free_radius_mm;
  for (const PoseState& p : env.poses) {
    const double rw = route.At(p.s).bore_radius;
    double fm = std::min(hi - rw, rw - lo);
    at(fit, fm, -1, p, [&] { return
       rw > hi ? "bore radius " + F(rw) + " mm is beyond the modules' reach (free radius " + F(hi) + " mm): no wall contact"
       : rw < lo ? "bore radius " + F(rw) + " mm is inside the modules' fully compressed radius " + F(lo) + " mm: cannot enter"
                 : "bore radius " + F(rw) + " mm within the modules' reach " + F(lo) + ".." + F(hi) + " mm"; });
    for (int i = 0; i < 3; ++i) {
      const ModuleState& m = p.modules[i];
      at(stroke, robot.stroke_mm - m.MaxCompression(), i, p, [&] { return
         std::string("module ") + Id(i) + " compressed " + F(m.MaxCompression()) + " mm (front " + F(m.c_front) +
             ", rear " + F(m.c_rear) + "), stroke " + F(robot.stroke_mm) + " mm"; });
      at(tilt, robot.tilt_limit_deg - m.tilt_deg, i, p, [&] { return
         std::string("module ") + Id(i) + " tilted " + F(m.tilt_deg, 3) + " deg, limit " + F(robot.tilt_limit_deg, 3) + " deg"; });
      at(contact, m.contacts - 1.0 - (p.balanced ? 0.0 : 1.0), i, p, [&] {
        std::string cm = std::string("module ") + Id(i) + " has " + std::to_string(m.contacts) + " of " +
                         std::to_string(robot.roller_offsets_mm.size()) + " rollers on the wall";
        if (m.contacts == 0)
          cm += std::isfinite(m.gap_mm) ? " (nearest " + F(m.gap_mm) + " mm off it)" : " (an opening: no wall along the module)";
        if (!p.balanced) cm += "; the body is not held (no balance of forces)";
        return cm;
      });
    }
    at(chassis, p.chassis_clearance_mm - robot.clearance_margin_mm, -1, p, [&] { return
       "chassis " + F(p.chassis_clearance_mm) + " mm from the wall, margin " + F(robot.clearance_margin_mm) + " mm"; });
    const double weight = robot.mass_kg * kGravity;
    TractionCapacity c = Capacity(robot, p);
    const double rolling = robot.rolling_resistance_coefficient *
                           (p.modules[0].normal_n + p.modules[1].normal_n + p.modules[2].normal_n);
    const double need = robot.traction_safety_factor * weight * std::max(0.0, p.climb) + rolling;
    at(traction, c.ood3 - need, -1, p, [&] { return
         "3-OOD traction " + F(c.ood3, 1) + " N (3 mu min N: equal output torques) against " + F(need, 1) +
             " N (" + F(robot.traction_safety_factor, 2) + " x weight along the pipe + rolling resistance " +
             F(rolling, 1) + " N); cascade " + F(c.cascade, 1) + " N, locked " + F(c.locked, 1) + " N" +
             (c.ood3 <= 0 ? "; a module without normal force lets its output spin free, so the open differential passes no torque" : ""); });
  }
  // Branch: a route into a tee's branch cannot be followed.
  int turns = 0;
  for (const auto& f : net.fittings)
    if (f.type == network::FittingType::kTee && f.follow_branch) {
      if (turns == 0) {
        branch.index = f.index;
        branch.type = "tee";
        branch.s_mm = route.fittings()[f.index].s0;
        branch.message = "route[" + std::to_string(f.index) +
                         "] turns into a tee's branch: a passive three-module robot cannot steer "
                         "into a 90° branch (its modules press on the run's wall; nothing turns the "
                         "body, and the run's far wall blocks it)";
      }
      ++turns;
    }
  branch.margin = -turns;
  if (turns == 0) branch.message = "the route does not turn into a tee's branch";
  std::vector<Verdict> out = {fit, stroke, tilt, contact, chassis, traction, branch};
  for (Verdict& v : out) {
    if (v.margin < 0)
      v.status = Status::kFail;
    else if (v.name == "contact" && v.margin < 1)
      v.status = Status::kWarn;
    else
      v.status = Status::kPass;
  }
  return out;
}

bool CheckResult::Failed(bool strict) const {
  for (const Verdict& v : worst)
    if (v.status == Status::kFail || (strict && v.status == Status::kWarn)) return true;
  return false;
}

namespace {
// The verdicts of one orientation in chunks of stations, so memory stays bounded on any route
// length: each chunk's worst places merged in order (the first of equal margins kept, as
// Verdicts does), the continuation carried across chunks. Same result as Verdicts over
// ComputeEnvelope of all the stations.
std::vector<Verdict> VerdictsAlong(const network::Route& route, const robot::Robot& robot,
                                   const PoseSolver& solver, const std::vector<double>& stations,
                                   double mu_deg) {
  constexpr size_t kChunk = 4096;
  OrientationEnvelope env;
  env.mu_deg = mu_deg;
  env.poses.reserve(std::min(kChunk, stations.size()));
  PoseState last, before;
  size_t done = 0;
  std::vector<Verdict> worst;
  for (size_t a = 0; a < stations.size(); a += kChunk) {
    env.poses.clear();
    const size_t b = std::min(a + kChunk, stations.size());
    for (size_t k = a; k < b; ++k) {
      const size_t n = env.poses.size();
      const PoseState* l = n >= 1 ? &env.poses[n - 1] : (done >= 1 ? &last : nullptr);
      const PoseState* p = n >= 2 ? &env.poses[n - 2] : (n == 1 ? (done >= 1 ? &last : nullptr) : (done >= 2 ? &before : nullptr));
      env.poses.push_back(SolveNext(solver, stations[k], mu_deg, l, p));
    }
    const size_t n = env.poses.size();
    before = n >= 2 ? env.poses[n - 2] : last;
    last = env.poses[n - 1];
    done += n;
    std::vector<Verdict> v = Verdicts(route, robot, env);
    if (worst.empty()) {
      worst = std::move(v);
    } else {
      for (size_t i = 0; i < v.size(); ++i)
        if (v[i].margin < worst[i].margin) worst[i] = std::move(v[i]);
    }
  }
  return worst;
}
}  // namespace

CheckResult Check(const network::Route& route, const robot::Robot& robot, const WallModel& wall,
                  const std::vector<double>& mus, double step_mm, int threads_wanted) {
  PoseSolver solver(route, robot, wall);
  const std::vector<double> stations = Stations(route, robot, step_mm);
  // Orientations are independent (the solver is stateless; each envelope warm-starts only along
  // its own stations): solve them on every core, combine in order, so the result does not
  // depend on the number of threads. The CGAL mesh's lazily built search trees are not shared
  // across threads, so a wall on the mesh runs on one.
  std::vector<std::vector<Verdict>> per(mus.size());
  unsigned threads = threads_wanted > 0 ? static_cast<unsigned>(threads_wanted)
                                        : std::max(1u, std::thread::hardware_concurrency());
  if (wall.UsesMesh()) threads = 1;
  threads = std::min<unsigned>(threads, static_cast<unsigned>(mus.size()));
  std::vector<std::exception_ptr> errors(threads);
  auto work = [&](unsigned t) {
    try {
      for (size_t k = t; k < mus.size(); k += threads)
        per[k] = VerdictsAlong(route, robot, solver, stations, mus[k]);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  if (threads <= 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work, t);
    for (auto& th : pool) th.join();
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  CheckResult r;
  for (size_t k = 0; k < mus.size(); ++k) {
    std::vector<Verdict>& v = per[k];
    if (r.worst.empty()) {
      r.worst = v;
    } else {
      for (size_t i = 0; i < v.size(); ++i)
        if (v[i].margin < r.worst[i].margin) r.worst[i] = v[i];
    }
    r.by_orientation.emplace_back(mus[k], std::move(v));
  }
  return r;
}

}  // namespace pipeclimb::analysis
