#include "kinematics/paths.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/errors.h"
#include "core/text.h"
#include "core/units.h"

namespace pipeclimb::kinematics {

using network::Segment;
using network::Vec3;

std::array<Vec3, 3> ModuleDirections(const network::Frame& f, double mu_deg) {
  std::array<Vec3, 3> u;
  for (int i = 0; i < 3; ++i) {
    double a = units::Rad(mu_deg + 120.0 * i);
    u[i] = std::cos(a) * f.e1 + std::sin(a) * f.e2;
  }
  return u;
}

double FittingPaths::Spread() const {
  double lo = tracks[0].speed_ratio, hi = lo;
  for (const auto& t : tracks) {
    lo = std::min(lo, t.speed_ratio);
    hi = std::max(hi, t.speed_ratio);
  }
  return hi - lo;
}

Timeline MakeTimeline(const network::Route& route, const robot::Robot& robot) {
  Timeline t;
  t.body_speed_mm_s = robot.BodySpeedMmS();
  t.start_s_mm = 0.5 * robot.robot_length_mm;
  t.end_s_mm = route.length() - 0.5 * robot.robot_length_mm;
  const auto& last = route.network().fittings.back();
  if (last.type() == network::FittingType::kCap) {
    // A capped end: the robot's front stops where the cap's dished head begins.
    const double head = 0.5 * last.pipe.bore_radius_mm();
    t.end_s_mm = route.fittings().back().s0 + last.run_mm() - head - 0.5 * robot.robot_length_mm;
  }
  if (t.end_s_mm < t.start_s_mm)
    throw InputError(route.network().file, {}, "route",
                     "the route (" + text::ShownNumber(route.length()) +
                         " mm of centreline) is too short for the robot (" +
                         text::ShownNumber(robot.robot_length_mm) +
                         " mm long): its body centre has no room to move (allowed: a route at "
                         "least one robot length long)");
  t.traverse_time_s = (t.end_s_mm - t.start_s_mm) / t.body_speed_mm_s;
  return t;
}

OrientationPaths ComputePaths(const network::Route& route, const robot::Robot& robot,
                              const Timeline& timeline, double mu_deg) {
  OrientationPaths out;
  out.mu_deg = mu_deg;
  const auto& segs = route.segments();
  std::array<double, 3> ca, sa;  // module angle in the transported frame
  for (int i = 0; i < 3; ++i) {
    double a = units::Rad(mu_deg + 120.0 * i);
    ca[i] = std::cos(a);
    sa[i] = std::sin(a);
  }
  const double v = timeline.body_speed_mm_s;
  out.fittings.reserve(route.fittings().size());
  for (const auto& g : route.fittings()) {
    FittingPaths fp;
    fp.index = g.index;
    fp.centerline_mm = g.s1 - g.s0;
    for (int k = g.first_segment; k < g.first_segment + g.segment_count; ++k) {
      const Segment& seg = segs[k];
      if (k > g.first_segment && (seg.f0.t - segs[k - 1].f0.t).norm() > 1e-9 &&
          segs[k - 1].kind == Segment::Kind::kLine)
        fp.corner = true;
      for (int i = 0; i < 3; ++i) {
        if (seg.kind == Segment::Kind::kArc) {
          // (P 15) for every track and every arc: Theta (R - r cos theta_i), cos theta_i = u_i . n.
          double c = ca[i] * seg.f0.e1.dot(seg.normal0) + sa[i] * seg.f0.e2.dot(seg.normal0);
          fp.cos_theta[i] = c;
          fp.tracks[i].path_mm += seg.angle_rad * (seg.radius - seg.r0 * c);
        } else {
          // A straight contact line: centre-line chord plus the change of bore radius along u_i.
          Vec3 u = ca[i] * seg.f0.e1 + sa[i] * seg.f0.e2;
          fp.tracks[i].path_mm += (seg.length * seg.dir + (seg.r1 - seg.r0) * u).norm();
        }
      }
    }
    for (int i = 0; i < 3; ++i) {
      TrackPath& tp = fp.tracks[i];
      tp.speed_ratio = tp.path_mm / fp.centerline_mm;
      tp.speed_mm_s = tp.speed_ratio * v;
      out.total_path_mm[i] += tp.path_mm;
    }
    auto clock = [&](double s) {
      return std::clamp((s - timeline.start_s_mm) / v, 0.0, timeline.traverse_time_s);
    };
    fp.t_enter_s = clock(g.s0);
    fp.t_leave_s = clock(g.s1);
    double spread = fp.Spread();
    if (spread > out.widest_spread) {
      out.widest_spread = spread;
      out.widest_fitting = fp.index;
    }
    out.fittings.push_back(fp);
  }
  return out;
}

std::vector<double> SweepAngles(double step_deg) {
  std::vector<double> mus;
  const int n = static_cast<int>(std::ceil(120.0 / step_deg - 1e-9));
  for (int k = 0; k < n; ++k) mus.push_back(k * step_deg);
  return mus;
}

}  // namespace pipeclimb::kinematics
