#include "verdicts/verdicts.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <sstream>
#include <thread>

#include "core/format.h"
#include "core/ids.h"
#include "kinematics/paths.h"

namespace pipeclimb::verdicts {

using mechanics::ModuleState;
using mechanics::OrientationEnvelope;
using mechanics::PoseSolver;
using mechanics::PoseState;
using mechanics::Stations;
using mechanics::WallModel;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string F(double v, int d = 2) { return format::Fixed(v, d); }

}  // namespace

std::string_view ToString(CheckKind c) {
  switch (c) {
    case CheckKind::kFit:
      return "fit";
    case CheckKind::kStroke:
      return "stroke";
    case CheckKind::kTilt:
      return "tilt";
    case CheckKind::kContact:
      return "contact";
    case CheckKind::kChassis:
      return "chassis";
    case CheckKind::kTraction:
      return "traction";
    case CheckKind::kBranch:
      return "branch";
  }
  return "?";
}

std::string_view ToString(Status s) {
  switch (s) {
    case Status::kPass:
      return "pass";
    case Status::kWarn:
      return "warn";
    case Status::kFail:
      return "fail";
  }
  return "?";
}

double FitMargin(const robot::Robot& robot, double rw) {
  const double lo = robot.free_radius_mm - robot.stroke_mm, hi = robot.free_radius_mm;
  return std::min(hi - rw, rw - lo);
}
double StrokeMargin(const robot::Robot& robot, const ModuleState& m) {
  return robot.stroke_mm - m.MaxCompression();
}
double TiltMargin(const robot::Robot& robot, const ModuleState& m) {
  return robot.tilt_limit_deg - m.tilt_deg;
}
double ChassisMargin(const robot::Robot& robot, const PoseState& p) {
  return p.chassis_clearance_mm - robot.clearance_margin_mm;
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
  auto make = [&](CheckKind kind, const char* unit) {
    Verdict v;
    v.check = kind;
    v.unit = unit;
    v.mu_deg = env.mu_deg;
    v.margin = kInf;
    return v;
  };
  Verdict fit = make(CheckKind::kFit, "mm"), stroke = make(CheckKind::kStroke, "mm"),
          tilt = make(CheckKind::kTilt, "deg"), contact = make(CheckKind::kContact, "rollers"),
          chassis = make(CheckKind::kChassis, "mm"), traction = make(CheckKind::kTraction, "N"),
          branch = make(CheckKind::kBranch, "turns");
  // Records a new worst place; the message is only formatted then.
  auto at = [&](Verdict& v, double margin, int module, const PoseState& p, auto&& msg) {
    if (margin >= v.margin) return;
    v.margin = margin;
    v.module = module;
    v.index = p.fitting;
    v.type = std::string(network::ToString(net.fittings[p.fitting].type()));
    v.s_mm = p.s;
    v.message = msg();
  };
  const double lo = robot.free_radius_mm - robot.stroke_mm, hi = robot.free_radius_mm;
  for (const PoseState& p : env.poses) {
    const double rw = route.At(p.s).bore_radius;
    at(fit, FitMargin(robot, rw), -1, p, [&] {
      return rw > hi ? "bore radius " + F(rw) + " mm is beyond the modules' reach (free radius " +
                           F(hi) + " mm): no wall contact"
             : rw < lo
                 ? "bore radius " + F(rw) + " mm is inside the modules' fully compressed radius " +
                       F(lo) + " mm: cannot enter"
                 : "bore radius " + F(rw) + " mm within the modules' reach " + F(lo) + ".." +
                       F(hi) + " mm";
    });
    for (int i = 0; i < 3; ++i) {
      const ModuleState& m = p.modules[i];
      at(stroke, StrokeMargin(robot, m), i, p, [&] {
        return std::string("module ") + TrackLetter(i) + " compressed " + F(m.MaxCompression()) +
               " mm (front " + F(m.c_front) + ", rear " + F(m.c_rear) + "), stroke " +
               F(robot.stroke_mm) + " mm";
      });
      at(tilt, TiltMargin(robot, m), i, p, [&] {
        return std::string("module ") + TrackLetter(i) + " tilted " + F(m.tilt_deg, 3) +
               " deg, limit " + F(robot.tilt_limit_deg, 3) + " deg";
      });
      at(contact, m.contacts - 1.0 - (p.balanced ? 0.0 : 1.0), i, p, [&] {
        std::string cm = std::string("module ") + TrackLetter(i) + " has " +
                         std::to_string(m.contacts) + " of " +
                         std::to_string(robot.roller_offsets_mm.size()) + " rollers on the wall";
        if (m.contacts == 0)
          cm += std::isfinite(m.gap_mm) ? " (nearest " + F(m.gap_mm) + " mm off it)"
                                        : " (an opening: no wall along the module)";
        if (!p.balanced) cm += "; the body is not held (no balance of forces)";
        return cm;
      });
    }
    at(chassis, ChassisMargin(robot, p), -1, p, [&] {
      return "chassis " + F(p.chassis_clearance_mm) + " mm from the wall, margin " +
             F(robot.clearance_margin_mm) + " mm";
    });
    const double weight = robot.mass_kg * units::kGravity;
    TractionCapacity c = Capacity(robot, p);
    const double rolling = robot.rolling_resistance_coefficient *
                           (p.modules[0].normal_n + p.modules[1].normal_n + p.modules[2].normal_n);
    const double need = robot.traction_safety_factor * weight * std::max(0.0, p.climb) + rolling;
    at(traction, c.ood3 - need, -1, p, [&] {
      return "3-OOD traction " + F(c.ood3, 1) + " N (3 mu min N: equal output torques) against " +
             F(need, 1) + " N (" + F(robot.traction_safety_factor, 2) +
             " x weight along the pipe + rolling resistance " + F(rolling, 1) + " N); cascade " +
             F(c.cascade, 1) + " N, locked " + F(c.locked, 1) + " N" +
             (c.ood3 <= 0 ? "; a module without normal force lets its output spin free, so the "
                            "open differential passes no torque"
                          : "");
    });
  }
  // Branch: a route into a tee's branch cannot be followed.
  int turns = 0;
  for (const auto& f : net.fittings)
    if (f.IntoBranch()) {
      if (turns == 0) {
        branch.index = f.index;
        branch.type = "tee";
        branch.s_mm = route.fittings()[f.index].s0;
        branch.message =
            "route[" + std::to_string(f.index) +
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
    else if (v.check == CheckKind::kContact && v.margin < 1)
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
// Verdicts does), the continuation carried across chunks by ForEachPose. Same result as
// Verdicts over ComputeEnvelope of all the stations.
std::vector<Verdict> VerdictsAlong(const network::Route& route, const robot::Robot& robot,
                                   const PoseSolver& solver, const std::vector<double>& stations,
                                   double mu_deg) {
  constexpr size_t kChunk = 4096;
  OrientationEnvelope env;
  env.mu_deg = mu_deg;
  env.poses.reserve(std::min(kChunk, stations.size()));
  std::vector<Verdict> worst;
  auto fold = [&] {
    std::vector<Verdict> v = Verdicts(route, robot, env);
    if (worst.empty()) {
      worst = std::move(v);
    } else {
      for (size_t i = 0; i < v.size(); ++i)
        if (v[i].margin < worst[i].margin) worst[i] = std::move(v[i]);
    }
    env.poses.clear();
  };
  ForEachPose(solver, stations, mu_deg, [&](const PoseState& p) {
    env.poses.push_back(p);
    if (env.poses.size() == kChunk) fold();
  });
  if (!env.poses.empty() || worst.empty()) fold();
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

}  // namespace pipeclimb::verdicts
