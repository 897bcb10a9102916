#include "verdicts/traverse.h"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <limits>

#include "core/format.h"
#include "core/ids.h"
#include "kinematics/paths.h"
#include "verdicts/sections.h"

namespace pipeclimb::verdicts {

using detail::GeometryKey;
using detail::kSameStateMm;
using detail::SectionKey;
using mechanics::BodyDof;
using mechanics::PoseSolver;
using mechanics::PoseState;
using mechanics::SolverWarm;
using network::FittingType;
using network::Segment;
using network::Vec3;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Where along the body something meets the wall: the rollers and the chassis stations.
std::vector<double> Probes(const robot::Robot& r) {
  std::vector<double> x = r.roller_offsets_mm;
  for (double c : {-0.5 * r.chassis_length_mm, 0.0, 0.5 * r.chassis_length_mm}) x.push_back(c);
  std::sort(x.begin(), x.end());
  return x;
}

// How far along the route a probe's wall contact can lie from its nominal arc position: the
// body's offset and tilt carry a ray along the axis by up to rho_free tan(10°), plus a millimetre.
double Slack(const robot::Robot& r) { return r.free_radius_mm * std::tan(units::Rad(10.0)) + 1; }

// Can the pose not change while every probe stays within [lo, hi] of arc length? Straights of one
// bore (consecutive pipes are collinear), or one arc whose axis is vertical (the frame turns
// about the vertical, so gravity is the same in it throughout: the torus's symmetry).
bool ConstantRegion(const network::Route& route, double lo, double hi) {
  lo = std::max(lo, 0.0);
  hi = std::min(hi, route.length());
  if (hi < lo) return false;
  const int s0 = route.SegmentAt(lo), s1 = route.SegmentAt(hi);
  const auto& segs = route.segments();
  const auto& fits = route.network().fittings;
  const Segment& first = segs[s0];
  if (first.kind == Segment::Kind::kArc) {
    return s0 == s1 && std::abs(first.binormal.z()) >= 1 - 1e-12 &&
           !fits[first.fitting].IntoBranch();
  }
  for (int i = s0; i <= s1; ++i) {
    const Segment& sg = segs[i];
    if (sg.kind != Segment::Kind::kLine || fits[sg.fitting].type() != FittingType::kPipe ||
        sg.r0 != first.r0 || sg.r1 != first.r0)
      return false;
  }
  return true;
}

struct Sample {
  double s = 0;
  int epoch = 0;  ///< snaps before it: poses of one epoch lie on one equilibrium
  PoseState pose;
  PoseMargins m;
  bool ok() const { return !m.Failure(); }
};

// Which rollers touch and which linkages sit on their stops: what a change of contact changes.
struct Signature {
  std::array<uint32_t, 3> bits{};
  bool balanced = true;
  bool operator==(const Signature&) const = default;
};
Signature SignatureOf(const PoseState& p) {
  Signature g;
  g.balanced = p.balanced;
  for (int i = 0; i < 3; ++i) {
    const auto& m = p.modules[i];
    g.bits[i] = m.touching | (m.c_front == 0 ? 1u << 16 : 0u) | (m.c_rear == 0 ? 1u << 17 : 0u) |
                static_cast<uint32_t>(m.rim_contacts) << 18;
  }
  return g;
}

// Tolerances of the located margins by check: what "the same" means across search spacings.
double Tolerance(CheckKind c) {
  switch (c) {
    case CheckKind::kTilt:
      return 0.05;  // degrees
    case CheckKind::kTraction:
      return 1.0;  // N
    default:
      return 0.05;  // mm
  }
}

constexpr std::array<CheckKind, 4> kSmooth = {CheckKind::kStroke, CheckKind::kTilt,
                                              CheckKind::kChassis, CheckKind::kTraction};

// How far apart two poses are: the centre's offset plus the tilt times a 100 mm lever (mm).
double Distance(const BodyDof& a, const BodyDof& b) {
  return std::hypot(a.delta_e1 - b.delta_e1, a.delta_e2 - b.delta_e2) +
         100.0 * std::hypot(a.tilt_e1 - b.tilt_e1, a.tilt_e2 - b.tilt_e2);
}

// Did a solve follow the equilibrium the robot is on, or did it land on another one (past a
// fold, or a second equilibrium of the same contacts)? Along one equilibrium the pose moves
// smoothly, so it lands near the guess predicted from the poses before: within a quarter
// millimetre, plus 0.2 mm per millimetre of step, plus half the predicted move (mm of pose:
// docs/model.md §7). A larger move is taken only once the step is kLocateMm: a snap.
bool Continuous(const Sample& lo, const BodyDof& guess, const Sample& c) {
  if (!lo.pose.balanced || !c.pose.balanced) return true;
  return Distance(c.pose.dof, guess) <=
         0.25 + 0.2 * std::abs(c.s - lo.s) + 0.5 * Distance(guess, lo.pose.dof);
}

BodyDof Between(const Sample& l, const Sample& r, double s) {
  if (l.pose.balanced && r.pose.balanced && r.s > l.s) {
    const double w = (s - l.s) / (r.s - l.s);
    const BodyDof &a = l.pose.dof, &b = r.pose.dof;
    return {a.delta_e1 + w * (b.delta_e1 - a.delta_e1), a.delta_e2 + w * (b.delta_e2 - a.delta_e2),
            a.tilt_e1 + w * (b.tilt_e1 - a.tilt_e1), a.tilt_e2 + w * (b.tilt_e2 - a.tilt_e2)};
  }
  if (l.pose.balanced) return l.pose.dof;
  if (r.pose.balanced) return r.pose.dof;
  return {};
}

}  // namespace

double BranchStop(const network::Route& route, const robot::Robot& robot, double from_s) {
  for (const auto& f : route.network().fittings)
    if (const network::Tee* tee = f.get<network::Tee>(); tee && tee->follow_branch) {
      const double s =
          route.fittings()[f.index].s0 + tee->center_to_end_mm - 0.5 * robot.robot_length_mm;
      if (s >= from_s) return s;
    }
  return kInf;
}

Traversal Traverse(const network::Route& route, const robot::Robot& robot, const PoseSolver& solver,
                   double mu_deg, double step_mm, bool reuse_sections, double from_s,
                   const mechanics::BodyDof* first_guess) {
  Traversal T;
  T.mu_deg = mu_deg;
  const kinematics::Timeline tl = kinematics::MakeTimeline(route, robot);
  const double b = tl.end_s_mm;
  const double a = std::clamp(from_s, tl.start_s_mm, b);
  const bool mid_start = a > tl.start_s_mm;
  T.start_s = a;
  T.end_s = b;
  // A turn behind a robot that starts further on is not in its way.
  const double branch_s = BranchStop(route, robot, a);
  for (auto& w : T.worst) w.margin = kInf;

  // ---- Events: where a probe meets a fitting boundary, a tee opening's edge or the branch turn.
  const std::vector<double> probes = Probes(robot);
  const double slack = Slack(robot);
  const double x_lo = probes.front() - slack, x_hi = probes.back() + slack;
  std::vector<double> ev = {a, b};
  auto add = [&](double e) {
    if (e > a && e < b) ev.push_back(e);
  };
  const auto& fits = route.fittings();
  for (size_t i = 1; i < fits.size(); ++i) {
    for (double x : probes) add(fits[i].s0 - x);
    add(fits[i].s0 - x_lo);
    add(fits[i].s0 - x_hi);
  }
  for (const auto& f : route.network().fittings)
    if (const network::Tee* tee = f.get<network::Tee>(); tee && !tee->follow_branch) {
      const double c = fits[f.index].s0 + tee->center_to_end_mm;
      const double rb = tee->branch.bore_radius_mm();
      for (double edge : {c - rb, c + rb}) {
        for (double x : robot.roller_offsets_mm) add(edge - x);
        add(edge - x_lo);
        add(edge - x_hi);
      }
    }
  if (std::isfinite(branch_s)) add(branch_s);
  std::sort(ev.begin(), ev.end());
  ev.erase(
      std::unique(ev.begin(), ev.end(), [](double x, double y) { return std::abs(x - y) < 1e-6; }),
      ev.end());

  // ---- Poses: in order along the route from the previous ones (continuation), and between two
  // known ones for the searches.
  SolverWarm warm;
  int snaps = 0;
  auto solve = [&](double s, const BodyDof& guess, SolverWarm* w, bool wide = false) {
    Sample x;
    x.s = s;
    x.epoch = snaps;
    x.pose = solver.Solve(s, mu_deg, guess, w, wide);
    x.m = Margins(route, robot, x.pose, branch_s);
    ++T.poses;
    return x;
  };
  auto consider = [&](const Sample& x) {
    for (int c = 0; c < kCheckCount; ++c)
      if (x.m.margin[c] < T.worst[c].margin) {
        T.worst[c].margin = x.m.margin[c];
        T.worst[c].pose = x.pose;
        T.worst[c].margins = x.m;
      }
  };
  bool stopped = false;
  // From a pose that passes towards s by continuation (each pose from the last), halving the
  // step where a pose fails and growing it again after each success: the robot gets to s (the
  // pose there), or its first failing pose is located to kLocateMm and the traverse stops.
  auto advance = [&](Sample lo, double target, const Sample* before = nullptr,
                     bool record = true) -> std::optional<Sample> {
    std::optional<Sample> prev;  // the pose before lo, for the guess
    if (before && before->s < lo.s) prev = *before;
    double step = target - lo.s;
    while (true) {
      const double s1 = std::min(target, lo.s + step);
      SolverWarm w = warm;
      const BodyDof guess = mechanics::Extrapolate(&lo.pose, prev ? &prev->pose : nullptr, s1);
      Sample c = solve(s1, guess, &w);
      const bool jumped = c.ok() && !Continuous(lo, guess, c);
      if (c.ok() && !jumped) {
        consider(c);
        if (s1 >= target) return c;
        prev = std::move(lo);
        lo = std::move(c);
        step = std::min(2 * step, target - lo.s);
        continue;
      }
      if (step <= kLocateMm) {
        if (!c.pose.balanced || jumped) {
          // The equilibrium the robot followed ends here: it moves to the nearest one that holds
          // it, if any (a snap), and goes on from there.
          SolverWarm cold;
          Sample w = solve(c.s, lo.pose.dof, &cold, /*wide=*/true);
          // A jump the wide search does not better: the equilibrium the solve landed on.
          if (jumped && !w.pose.balanced) w = c;
          // Newton failing at one point is no fall: where the wall has a kink under a roller (a
          // grazing ray at an opening's edge) it may converge only a little further on. Up to
          // 4 kLocateMm past it (past the target too: the pose returned is then that one), an
          // equilibrium continuous with the last one is the robot going on along its
          // equilibrium (no snap).
          bool went_on = false;
          for (double d = 0.5 * kLocateMm; !w.pose.balanced && d <= 4 * kLocateMm; d *= 2) {
            const double sv = std::min(c.s + d, b);  // never past the traverse's end
            if (sv <= c.s) break;
            Sample v = solve(sv, lo.pose.dof, nullptr, /*wide=*/true);
            if (v.pose.balanced && v.ok() && Continuous(lo, lo.pose.dof, v)) {
              consider(v);
              if (v.s >= target) return v;
              prev = std::move(lo);
              lo = std::move(v);
              step = std::min(2 * kLocateMm, target - lo.s);
              went_on = true;
              break;
            }
          }
          if (went_on) continue;
          if (w.pose.balanced) {
            w.epoch = ++snaps;
            if (record) {
              const double shift = (w.pose.center_W - lo.pose.center_W).norm();
              T.events.push_back({w.s, -1,
                                  "the body snaps to the next equilibrium, " +
                                      format::Fixed(shift, 2) + " mm away"});
            }
            if (w.ok()) {
              consider(w);
              if (w.s >= target) return w;
              lo = std::move(w);
              prev.reset();
              step = target - lo.s;
              continue;
            }
            c = std::move(w);  // it snaps into a failing pose
          }
        }
        if (!record) return std::nullopt;
        T.reach_s = c.s;
        T.failure = *c.m.Failure();
        T.failure_margins = c.m;
        T.failure_pose = std::move(c.pose);
        stopped = true;
        return std::nullopt;
      }
      step *= 0.5;
    }
  };
  // The first change of contact after `lo`, before `hi` (a pose with other contacts, not
  // necessarily on the robot's equilibrium), located to kLocateMm by bisection; every pose on the
  // way by continuation from `lo`, so that the change is the one the robot meets. Returns the
  // pose just after it (nothing when a failure stops the robot on the way).
  // `seen`: the poses followed by earlier searches of this step (in s order); the nearest one
  // after `lo` of `lo`'s epoch with other contacts is a tighter bracket than `hi` (contacts often
  // change in a cascade within a fraction of a millimetre), and every pose followed here joins it.
  auto locate_contact = [&](Sample lo, Sample hi, std::optional<Sample> before,
                            std::vector<Sample>& seen) -> std::optional<Sample> {
    const Signature from = SignatureOf(lo.pose);
    bool hi_followed = false;
    for (const Sample& x : seen)
      if (x.s > lo.s && x.s < hi.s && x.epoch == lo.epoch && !(SignatureOf(x.pose) == from)) {
        hi = x;
        hi_followed = true;
        break;
      }
    while (hi.s - lo.s > kLocateMm) {
      const double m = 0.5 * (lo.s + hi.s);
      auto mid = advance(lo, m, before ? &*before : nullptr);
      if (!mid) return std::nullopt;
      if (mid->s >= hi.s) {  // stepped over a point Newton could not solve, past hi
        hi = std::move(*mid);
        hi_followed = true;
        break;
      }
      seen.insert(std::upper_bound(seen.begin(), seen.end(), mid->s,
                                   [](double v, const Sample& x) { return v < x.s; }),
                  *mid);
      if (SignatureOf(mid->pose) == from) {
        before = std::move(lo);
        lo = std::move(*mid);
      } else {
        hi = std::move(*mid);
        hi_followed = true;
      }
    }
    // A change of contact is a kink of the robot's path, not a jump: a bracket end reached by a
    // long step that lands on another equilibrium (the path left and came back within the step)
    // is solved again from the pose just before it.
    if (hi_followed && !Continuous(lo, lo.pose.dof, hi)) hi_followed = false;
    if (!hi_followed) {
      auto got = advance(lo, hi.s, before ? &*before : nullptr);
      if (!got) return std::nullopt;
      hi = std::move(*got);
      if (SignatureOf(hi.pose) == from) return hi;  // no change: the other pose was elsewhere
    }
    const Signature to = SignatureOf(hi.pose);
    if (from.balanced != to.balanced) return hi;  // a fall is a failure, reported as such
    for (int i = 0; i < 3; ++i) {
      const uint32_t diff = from.bits[i] ^ to.bits[i];
      if ((from.bits[i] >> 18) != (to.bits[i] >> 18))
        T.events.push_back({hi.s, i,
                            (to.bits[i] >> 18) > (from.bits[i] >> 18)
                                ? "its edge meets the rim of an opening"
                                : "its edge leaves the rim of an opening"});
      for (int k = 0; k < 18; ++k) {
        if (!(diff >> k & 1)) continue;
        const bool on = to.bits[i] >> k & 1;
        std::string what;
        if (k < 16)
          what =
              "roller " + std::to_string(k + 1) + (on ? " touches the wall" : " leaves the wall");
        else
          what = std::string(k == 16 ? "front" : "rear") + " linkage " +
                 (on ? "on its extension stop" : "off its extension stop");
        T.events.push_back({hi.s, i, what});
      }
    }
    return hi;
  };
  // The minimum of one check's margin between two poses (Brent's method), to kLocateMm.
  auto minimum = [&](CheckKind c, const Sample& l, const Sample& r) {
    const double len = r.s - l.s;
    const int bits =
        std::clamp(static_cast<int>(std::ceil(1 - std::log2(0.5 * kLocateMm / len))), 4, 40);
    Sample best;
    double best_m = kInf;
    auto f = [&](double x) {
      const double sx = l.s + x * len;
      const BodyDof guess = Between(l, r, sx);
      SolverWarm w = warm;
      Sample p = solve(sx, guess, &w);
      // By continuation from the left where the guess failed or left the equilibrium.
      if (!p.ok() || !Continuous(l, guess, p)) {
        if (auto q = advance(l, p.s, nullptr, false)) p = std::move(*q);
      }
      const double v = p.m[c];
      if (v < best_m) {
        best_m = v;
        best = std::move(p);
      }
      return v;
    };
    std::uintmax_t iters = 60;
    boost::math::tools::brent_find_minima(f, 0.0, 1.0, bits, iters);
    return best;
  };

  // ---- The walk.
  double h = step_mm;
  const double h_max = 8 * step_mm;
  std::optional<Sample> p2, p1;    // the two poses before the current one (in route order)
  bool p1_after_constant = false;  // p2 -> p1 crossed a constant stretch
  auto step_to = [&](double s, bool across_constant) {
    const PoseState* last = p1 ? &p1->pose : nullptr;
    const PoseState* before = p2 ? &p2->pose : nullptr;
    // Across a stretch where the pose is constant it is the last one; else extrapolated.
    const BodyDof guess = !last && first_guess      ? *first_guess
                          : across_constant && last ? last->dof
                                                    : mechanics::Extrapolate(last, before, s);
    Sample x = solve(s, guess, &warm);
    if (!p1 && mid_start && !x.pose.balanced) {
      SolverWarm cold;
      x = solve(s, guess, &cold, /*wide=*/true);
    }
    if (!x.ok() || (p1 && !Continuous(*p1, guess, x))) {
      if (!p1) {  // the first pose fails: it cannot start
        T.reach_s = x.s;
        T.failure = *x.m.Failure();
        T.failure_margins = x.m;
        T.failure_pose = std::move(x.pose);
        stopped = true;
        return;
      }
      auto got = advance(*p1, s, p2 ? &*p2 : nullptr);
      if (!got) return;
      x = std::move(*got);
    }
    // Each change of contact on the way, located; the pose at s is then the one reached from
    // the last of them by continuation (at most 64 changes per step).
    if (p1 && !across_constant) {
      Sample from = *p1;
      std::vector<Sample> seen;
      for (int n = 0; n < 64 && !(SignatureOf(from.pose) == SignatureOf(x.pose)); ++n) {
        auto after = locate_contact(from, x, n == 0 ? p2 : std::nullopt, seen);
        if (!after) return;
        if (after->s >= x.s) {
          x = std::move(*after);
          break;
        }
        from = std::move(*after);
        auto got = advance(from, s);
        if (!got) return;
        x = std::move(*got);
      }
    }
    consider(x);  // only now: a failure on the way stops the robot before x
    // A sampled local minimum at p1 of a smooth check: search its bracket when the margin
    // there could be below the worst so far (a lower bound from the neighbouring slopes).
    if (p2 && p1) {
      for (CheckKind c : kSmooth) {
        const double m0 = x.m[c], m1 = p1->m[c], m2 = p2->m[c];
        if (!(m1 <= m0 && m1 <= m2 && (m1 < m0 || m1 < m2)) || !std::isfinite(m1)) continue;
        // Within one equilibrium: a snap in the bracket cuts it at p1.
        const Sample& l = p1_after_constant || p2->epoch != p1->epoch ? *p1 : *p2;
        const Sample& r = across_constant || x.epoch != p1->epoch ? *p1 : x;
        if (r.s - l.s <= kLocateMm) continue;
        const double sl = std::abs(m1 - m2) / std::max(p1->s - p2->s, 1e-9);
        const double sr = std::abs(m0 - m1) / std::max(x.s - p1->s, 1e-9);
        const double bound = m1 - std::max(sl, sr) * (r.s - l.s);
        const double worst = T.worst[static_cast<int>(c)].margin;
        if (!(bound < worst - 0.1 * Tolerance(c))) continue;
        Sample best = minimum(c, l, r);
        if (!best.ok()) {
          auto got = advance(l, best.s);
          if (!got) return;
          best = std::move(*got);
        }
        consider(best);
      }
    }
    // The spacing follows the margins: doubled while a straight line through the last two poses
    // predicts every smooth margin to a quarter of its tolerance, halved (down to step_mm) when
    // it misses by more than the tolerance. Extremes are located by the searches above whatever
    // the spacing; this only spends the poses where the margins bend.
    if (p2 && p1 && !across_constant && !p1_after_constant && p1->s > p2->s) {
      double worst_ratio = 0;
      for (CheckKind c : kSmooth) {
        const double m0 = x.m[c], m1 = p1->m[c], m2 = p2->m[c];
        if (!std::isfinite(m0) || !std::isfinite(m1) || !std::isfinite(m2)) continue;
        const double pred = m1 + (m1 - m2) * (x.s - p1->s) / (p1->s - p2->s);
        worst_ratio = std::max(worst_ratio, std::abs(m0 - pred) / Tolerance(c));
      }
      if (worst_ratio < 0.25)
        h = std::min(2 * h, h_max);
      else if (worst_ratio > 1)
        h = std::max(0.5 * h, step_mm);
    }
    p2 = std::move(p1);
    p1 = std::move(x);
    p1_after_constant = across_constant;
  };

  // Sections: the stretches between constant ones. A section that looks to the robot as an
  // earlier one did (the same pipes and bends in the same frame and gravity, within reach of
  // every probe) and that it enters in the same state is traversed as that one was: the same
  // changes of contact, the same poses shifted along the route, nothing worse than that one
  // already reported (equal margins keep the first). The robot's state after it is solved again
  // at the shifted stations from the remembered poses (docs/model.md §7).
  struct Memo {
    SectionKey key;
    size_t geometry = 0;               // key.v's geometric part
    std::vector<ContactEvent> events;  // s from the section's start
    int snaps = 0;
    double h = 0;
    bool p1_after_constant = false;
    std::array<double, 2> s{};  // the last two poses, from the section's start
    std::array<BodyDof, 2> dof{};
    std::array<int, 2> epoch{};  // from the snaps before the section
  };
  std::vector<Memo> memo;
  std::vector<char> constant(ev.size() > 0 ? ev.size() - 1 : 0);
  for (size_t k = 0; k + 1 < ev.size(); ++k)
    constant[k] = ConstantRegion(route, ev[k] + x_lo + 1e-6, ev[k + 1] + x_hi - 1e-6);
  step_to(a, false);
  for (size_t k = 0; k + 1 < ev.size() && !stopped;) {
    if (constant[k]) {
      step_to(ev[k + 1], true);
      ++k;
      continue;
    }
    size_t kend = k;
    while (kend + 1 < ev.size() && !constant[kend]) ++kend;
    const double s0 = ev[k];
    // Arrived across a constant stretch: the spacing starts again at step_mm (the margins bend
    // where the stretch ends), and the state is the pose there (at both its ends).
    if (p1_after_constant) h = step_mm;
    Memo here;
    if (reuse_sections && p1 && p2 && p1_after_constant && p1->pose.balanced && p2->pose.balanced) {
      here.key = GeometryKey(route, s0, ev[kend], x_lo, x_hi, ev, k, kend, b);
      here.geometry = here.key.v.size();
      for (const Sample* x : {&*p1, &*p2})
        for (double d : {x->pose.dof.delta_e1, x->pose.dof.delta_e2, 100 * x->pose.dof.tilt_e1,
                         100 * x->pose.dof.tilt_e2})
          here.key.v.push_back(d);
      here.key.v.push_back(p1->epoch - p2->epoch);
    }
    const Memo* seen_before = nullptr;
    for (const Memo& m : memo)
      if (m.geometry == here.geometry && m.key.Matches(here.key, here.geometry)) seen_before = &m;
    if (seen_before) {
      const Memo& m = *seen_before;
      // The state after it, at the shifted stations (each an equilibrium there, or no replay).
      SolverWarm w = warm;
      std::array<Sample, 2> q;
      bool same = true;
      for (int j = 1; j >= 0 && same; --j) {
        q[j] = solve(s0 + m.s[j], m.dof[j], &w);
        q[j].epoch = snaps + m.epoch[j];
        same = q[j].pose.balanced && q[j].ok() && Distance(q[j].pose.dof, m.dof[j]) < kSameStateMm;
      }
      if (same) {
        for (const ContactEvent& e : m.events) T.events.push_back({s0 + e.s_mm, e.module, e.what});
        snaps += m.snaps;
        warm = w;
        h = m.h;
        p1_after_constant = m.p1_after_constant;
        p2 = std::move(q[1]);
        p1 = std::move(q[0]);
        k = kend;
        continue;
      }
    }
    const size_t events0 = T.events.size();
    const int snaps0 = snaps;
    for (size_t j = k; j < kend && !stopped; ++j) {
      const double lo = ev[j], hi = ev[j + 1];
      for (double s = lo; s < hi && !stopped;) {
        s = hi - s < 1.25 * h ? hi : s + h;
        step_to(s, false);
      }
    }
    if (!stopped && here.key.valid && p1 && p2) {
      for (size_t j = events0; j < T.events.size(); ++j)
        here.events.push_back({T.events[j].s_mm - s0, T.events[j].module, T.events[j].what});
      here.snaps = snaps - snaps0;
      here.h = h;
      here.p1_after_constant = p1_after_constant;
      here.s = {p1->s - s0, p2->s - s0};
      here.dof = {p1->pose.dof, p2->pose.dof};
      here.epoch = {p1->epoch - snaps0, p2->epoch - snaps0};
      memo.push_back(std::move(here));
    }
    k = kend;
  }
  if (!stopped) {
    T.complete = true;
    T.reach_s = b;
  }
  return T;
}

std::vector<double> ReachedStations(const Traversal& t, const std::vector<double>& display) {
  const double reach = t.complete ? t.end_s + 1e-9 : t.reach_s;
  std::vector<double> s;
  for (double x : display)
    if (x < reach) s.push_back(x);
  for (const auto& e : t.events)
    if (e.s_mm < reach) s.push_back(e.s_mm);
  for (const auto& w : t.worst)
    if (w.pose && w.pose->s < reach) s.push_back(w.pose->s);
  std::sort(s.begin(), s.end());
  s.erase(
      std::unique(s.begin(), s.end(), [](double x, double y) { return std::abs(x - y) < 1e-9; }),
      s.end());
  return s;
}

}  // namespace pipeclimb::verdicts
