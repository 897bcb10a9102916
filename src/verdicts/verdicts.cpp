#include "verdicts/verdicts.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <numeric>
#include <thread>

#include "core/format.h"
#include "core/ids.h"
#include "kinematics/paths.h"
#include "verdicts/traverse.h"

namespace pipeclimb::verdicts {

using mechanics::ModuleState;
using mechanics::PoseSolver;
using mechanics::PoseState;
using mechanics::WallModel;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Asked orientations further apart than this are not neighbours: no band boundary between them.
constexpr double kBandGapDeg = 10;
constexpr double kTieMargin = 1e-5;

std::string F(double v, int d = 2) { return format::Fixed(v, d); }
int I(CheckKind c) { return static_cast<int>(c); }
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

std::string_view UnitOf(CheckKind c) {
  switch (c) {
    case CheckKind::kTilt:
      return "deg";
    case CheckKind::kContact:
      return "rollers";
    case CheckKind::kTraction:
      return "N";
    case CheckKind::kBranch:
      return "turns";
    default:
      return "mm";
  }
}

std::string_view ToString(Status s) {
  switch (s) {
    case Status::kPass:
      return "pass";
    case Status::kWarn:
      return "warn";
    case Status::kFail:
      return "fail";
    case Status::kUnreached:
      return "unreached";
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

double MarginScale(const robot::Robot& r, CheckKind c) {
  switch (c) {
    case CheckKind::kStroke:
      return r.stroke_mm;
    case CheckKind::kTilt:
      return r.tilt_limit_deg;
    case CheckKind::kChassis:
      return std::max(
          1.0, r.free_radius_mm - r.stroke_mm - r.chassis_circumradius_mm - r.clearance_margin_mm);
    case CheckKind::kTraction:
      return r.traction_safety_factor * r.mass_kg * units::kGravity;
    default:
      return 0;
  }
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

double TractionNeed(const robot::Robot& robot, const PoseState& p) {
  const double weight = robot.mass_kg * units::kGravity;
  const double rolling = robot.rolling_resistance_coefficient *
                         (p.modules[0].normal_n + p.modules[1].normal_n + p.modules[2].normal_n);
  return robot.traction_safety_factor * weight * std::max(0.0, p.climb) + rolling;
}

std::optional<CheckKind> PoseMargins::Failure() const {
  for (int c = 0; c < kCheckCount; ++c)
    if (margin[c] < 0) return static_cast<CheckKind>(c);
  return std::nullopt;
}

PoseMargins Margins(const network::Route& route, const robot::Robot& robot, const PoseState& p,
                    double branch_s) {
  PoseMargins m;
  m.margin.fill(kInf);
  m.module.fill(-1);
  m.margin[I(CheckKind::kFit)] = FitMargin(robot, route.At(p.s).bore_radius);
  m.margin[I(CheckKind::kBranch)] = p.s >= branch_s - 1e-9 ? -1 : 0;
  auto fewest = [&] {
    int best = 0;
    for (int i = 1; i < 3; ++i)
      if (p.modules[i].Supports() < p.modules[best].Supports()) best = i;
    return best;
  };
  if (!p.balanced) {
    m.margin[I(CheckKind::kContact)] = -1;
    m.module[I(CheckKind::kContact)] = fewest();
    return m;
  }
  for (int i = 0; i < 3; ++i) {
    const ModuleState& mod = p.modules[i];
    auto take = [&](CheckKind c, double v) {
      if (v < m.margin[I(c)] - 1e-9) {  // ties (symmetric poses): the first module
        m.margin[I(c)] = v;
        m.module[I(c)] = i;
      }
    };
    take(CheckKind::kStroke, StrokeMargin(robot, mod));
    take(CheckKind::kTilt, TiltMargin(robot, mod));
  }
  const int few = fewest();
  m.margin[I(CheckKind::kContact)] = p.modules[few].Supports();
  m.module[I(CheckKind::kContact)] = few;
  m.margin[I(CheckKind::kChassis)] = ChassisMargin(robot, p);
  m.margin[I(CheckKind::kTraction)] = Capacity(robot, p).ood3 - TractionNeed(robot, p);
  return m;
}

std::string Describe(const network::Route& route, const robot::Robot& robot, CheckKind c,
                     const PoseState& p, const PoseMargins& pm) {
  const int i = pm.module[I(c)];
  const std::string mod = i >= 0 ? std::string("module ") + TrackLetter(i) : "";
  switch (c) {
    case CheckKind::kFit: {
      const double rw = route.At(p.s).bore_radius;
      const double lo = robot.free_radius_mm - robot.stroke_mm, hi = robot.free_radius_mm;
      return rw > hi ? "bore radius " + F(rw) + " mm is beyond the modules' reach (free radius " +
                           F(hi) + " mm): no wall contact"
             : rw < lo
                 ? "bore radius " + F(rw) + " mm is inside the modules' fully compressed radius " +
                       F(lo) + " mm: cannot enter"
                 : "bore radius " + F(rw) + " mm within the modules' reach " + F(lo) + ".." +
                       F(hi) + " mm";
    }
    case CheckKind::kStroke: {
      const ModuleState& m = p.modules[i];
      return mod + " compressed " + F(m.MaxCompression()) + " mm (front " + F(m.c_front) +
             ", rear " + F(m.c_rear) + "), stroke " + F(robot.stroke_mm) + " mm" +
             (pm[c] < 0 ? ": on its compression stop, the robot jams" : "");
    }
    case CheckKind::kTilt: {
      const ModuleState& m = p.modules[i];
      return mod + " tilted " + F(m.tilt_deg, 3) + " deg, limit " + F(robot.tilt_limit_deg, 3) +
             " deg" + (pm[c] < 0 ? ": its linkages cannot follow the wall" : "");
    }
    case CheckKind::kContact: {
      const ModuleState& m = p.modules[i];
      std::string s = mod + " has " + std::to_string(m.contacts) + " of " +
                      std::to_string(robot.roller_offsets_mm.size()) + " rollers on the wall";
      if (m.rim_contacts > 0)
        s += " and rests on the rim of an opening at " + std::to_string(m.rim_contacts) +
             (m.rim_contacts > 1 ? " edges" : " edge");
      if (m.Supports() == 0)
        s += std::isfinite(m.gap_mm) ? " (nearest " + F(m.gap_mm) + " mm off it)"
                                     : " (over an opening: no wall along the module)";
      if (!p.balanced)
        s += "; nothing holds the body there (no equilibrium within the bore): it falls";
      else if (m.Supports() == 1 && m.rim_contacts == 0)
        s += " (normal in a bend: the bar rests on one roller)";
      return s;
    }
    case CheckKind::kChassis:
      return "chassis " + F(p.chassis_clearance_mm) + " mm from the wall, margin " +
             F(robot.clearance_margin_mm) + " mm";
    case CheckKind::kTraction: {
      const TractionCapacity cap = Capacity(robot, p);
      const double need = TractionNeed(robot, p);
      return "3-OOD traction " + F(cap.ood3, 1) + " N (3 mu min N: equal output torques) against " +
             F(need, 1) + " N (" + F(robot.traction_safety_factor, 2) +
             " x weight along the pipe + rolling resistance); cascade " + F(cap.cascade, 1) +
             " N, locked " + F(cap.locked, 1) + " N" +
             (cap.ood3 <= 0 ? "; a module without normal force lets its output spin free, so the "
                              "open differential passes no torque"
                            : "");
    }
    case CheckKind::kBranch:
      for (const auto& f : route.network().fittings)
        if (f.IntoBranch())
          return pm[c] < 0
                     ? "route[" + std::to_string(f.index) +
                           "] turns into a tee's branch: a passive three-module robot cannot "
                           "steer into a 90° branch (its modules press on the run's wall; nothing "
                           "turns the body, and the run's far wall blocks it)"
                     : "the route turns into a tee's branch at route[" + std::to_string(f.index) +
                           "], beyond the robot's reach";
      return "the route does not turn into a tee's branch";
  }
  return "";
}

Status StatusOf(const robot::Robot& robot, CheckKind c, double margin) {
  if (margin < 0) return Status::kFail;
  if (c == CheckKind::kContact) return margin < 1 ? Status::kWarn : Status::kPass;
  const double scale = MarginScale(robot, c);
  if (scale > 0 && margin < kWarnFraction * scale) return Status::kWarn;
  return Status::kPass;
}

std::vector<FittingVerdict> PerFitting(const network::Route& route, const robot::Robot& robot,
                                       const Traversal& t, const std::vector<PoseState>& poses) {
  const auto& geoms = route.fittings();
  std::vector<FittingVerdict> out(geoms.size());
  for (size_t i = 0; i < geoms.size(); ++i) {
    out[i].index = static_cast<int>(i);
    out[i].worst_margin = out[i].worst_normalised = kInf;
    if (!t.complete && geoms[i].s0 > t.reach_s + 1e-9) out[i].status = Status::kUnreached;
  }
  const double branch_s = BranchStop(route, robot, t.start_s);
  for (const PoseState& p : poses) {
    if (p.fitting < 0 || p.fitting >= static_cast<int>(out.size())) continue;
    FittingVerdict& f = out[p.fitting];
    ++f.poses;
    const PoseMargins m = Margins(route, robot, p, branch_s);
    for (int k = 0; k < kCheckCount; ++k) {
      const auto c = static_cast<CheckKind>(k);
      const Status st = StatusOf(robot, c, m.margin[k]);
      if (st == Status::kWarn && f.status == Status::kPass) f.status = Status::kWarn;
      const double scale = MarginScale(robot, c);
      if (scale > 0 && std::isfinite(m.margin[k]) && m.margin[k] / scale < f.worst_normalised) {
        f.worst_normalised = m.margin[k] / scale;
        f.worst_margin = m.margin[k];
        f.worst_check = c;
        f.worst_s_mm = p.s;
      }
    }
  }
  if (t.failure_pose) {
    const int i = t.failure_pose->fitting;
    if (i >= 0 && i < static_cast<int>(out.size())) {
      out[i].status = Status::kFail;
      out[i].failure = true;
      out[i].failure_message =
          Describe(route, robot, t.failure, *t.failure_pose, t.failure_margins);
    }
  }
  return out;
}

namespace {

Verdict MakeVerdict(const network::Route& route, const robot::Robot& robot, CheckKind c, double mu,
                    const PoseState& p, const PoseMargins& m) {
  Verdict v;
  v.check = c;
  v.unit = std::string(UnitOf(c));
  v.mu_deg = mu;
  v.margin = m[c];
  v.status = StatusOf(robot, c, v.margin);
  v.module = m.module[I(c)];
  v.index = p.fitting;
  v.type = std::string(network::ToString(route.network().fittings[p.fitting].type()));
  v.s_mm = p.s;
  v.message = Describe(route, robot, c, p, m);
  return v;
}

Orientation Report(const network::Route& route, const robot::Robot& robot, const Traversal& t) {
  Orientation o;
  o.mu_deg = t.mu_deg;
  o.reach_mm = t.reach_s;
  o.complete = t.complete;
  o.poses = t.poses;
  bool warn = false;
  // A turn into a branch beyond the reach is not passed: it is not reached.
  const double branch_s = BranchStop(route, robot, t.start_s);
  const bool turn_unreached = std::isfinite(branch_s) && !t.complete && t.reach_s < branch_s - 1e-9;
  auto unreached = [&](CheckKind c, std::string message) {
    Verdict v;
    v.check = c;
    v.unit = std::string(UnitOf(c));
    v.mu_deg = t.mu_deg;
    v.margin = kInf;
    v.status = Status::kUnreached;
    v.message = std::move(message);
    return v;
  };
  for (int k = 0; k < kCheckCount; ++k) {
    const auto c = static_cast<CheckKind>(k);
    const bool failed_here = t.failure_pose && c == t.failure;
    Verdict v;
    if (failed_here) {
      v = MakeVerdict(route, robot, c, t.mu_deg, *t.failure_pose, t.failure_margins);
      o.first_failure = v;
      if (t.failure_pose->balanced) o.failure_dof = t.failure_pose->dof;
    } else if (c == CheckKind::kBranch && turn_unreached) {
      v = unreached(c, "not reached: the robot stops at s = " + format::Fixed(t.reach_s, 2) +
                           " mm, before the turn into a tee's branch");
    } else if (t.worst[k].pose) {
      v = MakeVerdict(route, robot, c, t.mu_deg, *t.worst[k].pose, t.worst[k].margins);
      const double scale = MarginScale(robot, c);
      if (scale > 0) o.normalised.push_back(v.margin / scale);
    } else {
      v = unreached(c, "not reached: the robot stops before any pose where this applies");
    }
    warn = warn || v.status == Status::kWarn;
    o.checks.push_back(std::move(v));
  }
  std::sort(o.normalised.begin(), o.normalised.end());
  o.min_normalised = o.normalised.empty() ? kInf : o.normalised.front();
  if (t.failure_pose) {
    o.verdict = Status::kFail;
  } else {
    o.verdict = warn ? Status::kWarn : Status::kPass;
  }
  return o;
}

// Runs f(k) for k in [0, n) on `threads` threads, each taking the next k when it is free
// (orientations differ in cost several times over); the exception of the smallest k failing is
// rethrown, so the error does not depend on the threads either.
template <class Fn>
void Parallel(size_t n, unsigned threads, Fn&& f) {
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(n)));
  std::vector<std::exception_ptr> errors(n);
  std::atomic<size_t> next{0};
  auto work = [&](unsigned) {
    for (size_t k = next++; k < n; k = next++) {
      try {
        f(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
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
}

std::string Direction(const network::Vec3& v) {
  const double z = v.z();
  if (z >= std::cos(units::Rad(15))) return "up";
  if (z <= -std::cos(units::Rad(15))) return "down";
  if (std::abs(z) <= std::sin(units::Rad(15))) return "horizontally, towards " + format::Vec(v, 2);
  return F(std::abs(units::Deg(std::asin(z))), 0) + "° " + (z > 0 ? "above" : "below") +
         " the horizontal, towards " + format::Vec(v, 2);
}

}  // namespace

Orientation Summarise(const network::Route& route, const robot::Robot& robot, const Traversal& t) {
  return Report(route, robot, t);
}

std::string_view CheckResult::Overall() const {
  size_t pass = 0;
  for (const auto& o : orientations) pass += o.verdict != Status::kFail;
  return pass == orientations.size() ? "pass" : pass == 0 ? "fail" : "partial";
}

const Orientation* CheckResult::Soonest() const {
  const Orientation* worst = nullptr;
  for (const auto& o : orientations)
    if (!worst || o.reach_mm < worst->reach_mm - 1e-9 ||
        (std::abs(o.reach_mm - worst->reach_mm) <= 1e-9 &&
         o.min_normalised < worst->min_normalised))
      worst = &o;
  return worst;
}

int CheckResult::Warnings() const {
  int n = 0;
  for (const auto& v : worst) n += v.status == Status::kWarn;
  return n;
}

bool CheckResult::Failed(bool strict) const {
  for (const auto& o : orientations)
    if (o.verdict == Status::kFail || (strict && o.verdict == Status::kWarn)) return true;
  return false;
}

CheckResult Check(const network::Route& route, const robot::Robot& robot, const WallModel& wall,
                  const std::vector<double>& mus, double step_mm, int threads_wanted) {
  PoseSolver solver(route, robot, wall);
  // Orientations are independent: solve them on every core, combine in order, so the result
  // does not depend on the number of threads. The CGAL mesh's lazily built search trees are not
  // shared across threads, so a wall on the mesh runs on one.
  unsigned threads = threads_wanted > 0 ? static_cast<unsigned>(threads_wanted)
                                        : std::max(1u, std::thread::hardware_concurrency());
  if (wall.UsesMesh()) threads = 1;
  auto traverse = [&](double mu) { return Traverse(route, robot, solver, mu, step_mm); };
  // A route with a mirror plane: of two asked rolls that mirror each other, the first asked is
  // traversed, the other reflected from it (traverse.h MirrorSum).
  const std::optional<double> mirror = MirrorSum(route, robot, wall);
  std::vector<int> mirror_of(mus.size(), -1);
  std::vector<size_t> direct;
  for (size_t k = 0; k < mus.size(); ++k) {
    if (mirror) {
      const double want = MirrorRoll(*mirror, mus[k]);
      for (size_t j : direct)
        if (std::abs(mus[j] - want) < 1e-9 && std::abs(mus[j] - mus[k]) > 1e-9) {
          mirror_of[k] = static_cast<int>(j);
          break;
        }
    }
    if (mirror_of[k] < 0) direct.push_back(k);
  }
  std::vector<Traversal> runs(mus.size());
  Parallel(direct.size(), threads, [&](size_t k) { runs[direct[k]] = traverse(mus[direct[k]]); });
  Parallel(mus.size(), threads, [&](size_t k) {
    if (mirror_of[k] >= 0) runs[k] = MirroredTraversal(runs[mirror_of[k]], *mirror, solver);
  });

  CheckResult r;
  const kinematics::Timeline tl = kinematics::MakeTimeline(route, robot);
  r.start_s_mm = tl.start_s_mm;
  r.end_s_mm = tl.end_s_mm;
  for (const Traversal& t : runs) {
    r.orientations.push_back(Report(route, robot, t));
    r.poses += t.poses;
  }
  for (const Orientation& o : r.orientations)
    for (size_t c = 0; c < o.checks.size(); ++c) {
      if (r.worst.size() <= c) {
        r.worst.push_back(o.checks[c]);
        continue;
      }
      const Verdict& v = o.checks[c];
      // Margins equal to within kTieMargin (a tenth of the records' last printed digit) are a
      // tie: the first asked keeps it, so solver noise never picks between equal orientations.
      if (v.status != Status::kUnreached &&
          (r.worst[c].status == Status::kUnreached || v.margin < r.worst[c].margin - kTieMargin))
        r.worst[c] = v;
    }

  // ---- The pass band: runs of passing orientations among the asked ones (sorted), each
  // boundary between neighbours located by bisection to kBandDeg. A sweep of the whole period
  // (uniform, n x step = 120°) wraps around.
  std::vector<size_t> order(mus.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return mus[x] < mus[y]; });
  const size_t n = order.size();
  auto passes = [&](size_t k) { return r.orientations[order[k]].verdict != Status::kFail; };
  bool periodic = n >= 2;
  if (periodic) {
    const double h = mus[order[1]] - mus[order[0]];
    for (size_t k = 1; k < n; ++k)
      periodic = periodic && std::abs(mus[order[k]] - mus[order[k - 1]] - h) < 1e-9;
    periodic = periodic && std::abs(n * h - 120) < 1e-9;
  }
  struct Boundary {
    size_t left;  // between sorted k and k+1 (mod n when periodic)
    double lo, hi;
    bool lo_passes;
    double at = 0;  // the passing end of the final bracket
  };
  std::vector<Boundary> bounds;
  for (size_t k = 0; k + 1 < n + (periodic ? 1 : 0); ++k) {
    const size_t k2 = (k + 1) % n;
    const double lo = mus[order[k]], hi = k2 == 0 ? mus[order[0]] + 120 : mus[order[k2]];
    if (hi - lo > kBandGapDeg || passes(k) == passes(k2)) continue;
    bounds.push_back({k, lo, hi, passes(k)});
  }
  std::vector<int> extra(bounds.size(), 0);
  Parallel(bounds.size(), threads, [&](size_t j) {
    Boundary& bd = bounds[j];
    double lo = bd.lo, hi = bd.hi;
    while (hi - lo > kBandDeg) {
      const double mid = 0.5 * (lo + hi);
      const Traversal t = traverse(std::fmod(mid, 120.0));
      extra[j] += t.poses;
      const bool ok = !t.failure_pose;
      ((ok == bd.lo_passes) ? lo : hi) = mid;
    }
    bd.at = bd.lo_passes ? lo : hi;
  });
  for (int e : extra) r.poses += e;
  // Walk the sorted orientations (around the period when it wraps, from a failing one, in
  // unwrapped degrees); each run of passes is an interval from its left boundary (or the first
  // asked) to its right one (or the last asked).
  auto boundary_after = [&](size_t k) -> const Boundary* {
    for (const auto& bd : bounds)
      if (bd.left == k) return &bd;
    return nullptr;
  };
  std::vector<std::array<double, 2>> band;
  size_t first = 0, steps = n;
  if (periodic) {
    size_t f = n;
    for (size_t k = 0; k < n && f == n; ++k)
      if (!passes(k)) f = k;
    if (f == n) {
      band.push_back({mus[order[0]], mus[order[0]] + 120});
      steps = 0;
    } else {
      first = f + 1;
    }
  }
  auto wrap = [&](size_t j) { return j >= n ? 120.0 : 0.0; };  // j: unwrapped position
  std::optional<double> from;
  for (size_t j = first; j < first + steps; ++j) {
    const size_t k = j % n;
    if (!passes(k)) continue;
    if (!from) {
      const Boundary* bd = j > 0 ? boundary_after((j - 1) % n) : nullptr;
      from = bd ? bd->at + wrap(j - 1) : mus[order[k]] + wrap(j);
    }
    const bool next_passes = (periodic || j + 1 < n) && passes((j + 1) % n);
    const Boundary* bd = boundary_after(k);
    if (!next_passes ||
        (!periodic && j + 1 < n && mus[order[j + 1]] - mus[order[j]] > kBandGapDeg)) {
      const double to = bd ? bd->at + wrap(j) : mus[order[k]] + wrap(j);
      band.push_back({*from, to});
      from.reset();
    }
  }
  for (auto iv : band) {
    if (iv[0] >= 120) iv = {iv[0] - 120, iv[1] - 120};
    if (periodic && iv[1] > 120 && iv[0] > 0) {
      r.pass_band_deg.push_back({iv[0], 120});
      r.pass_band_deg.push_back({0, iv[1] - 120});
    } else {
      r.pass_band_deg.push_back(iv);
    }
  }
  std::sort(r.pass_band_deg.begin(), r.pass_band_deg.end());

  r.evaluations = solver.Evaluations();

  // ---- The recommendation: the passing orientation whose smallest normalised margin is largest;
  // ties (within 1e-6: e.g. the riser's traction, the same at every roll) broken by the next
  // smallest, and so on (leximin); then the first asked.
  auto better = [](const Orientation& a, const Orientation& b) {
    for (size_t i = 0; i < std::min(a.normalised.size(), b.normalised.size()); ++i)
      if (std::abs(a.normalised[i] - b.normalised[i]) > 1e-6)
        return a.normalised[i] > b.normalised[i];
    return false;
  };
  const Orientation* best = nullptr;
  for (size_t k = 0; k < n; ++k) {
    const Orientation& o = r.orientations[order[k]];
    if (o.verdict != Status::kFail && (!best || better(o, *best))) best = &o;
  }
  if (best) r.recommended_mu_deg = best->mu_deg;

  // ---- What mu = 0 means.
  const network::Pose start = route.At(r.start_s_mm);
  const std::string& ref = route.mu_reference();
  r.mu_zero = (ref.rfind("inward", 0) == 0
                   ? "mu = 0 puts module A on the " + ref
                   : "mu = 0 points module A along the route's reference (" + ref + ")") +
              "; at the start module A points " + Direction(start.f.e1);

  return r;
}

}  // namespace pipeclimb::verdicts
