#include "dynamics/bends.h"

#include <algorithm>
#include <cmath>

namespace pipeclimb::dynamics {

BendMeter::BendMeter(const network::Route& route, const robot::Robot& robot) {
  double reach = 0;  // the farthest roller from the body centre, along the axis
  for (double x : robot.roller_offsets_mm) reach = std::max(reach, std::abs(x));
  for (const network::FittingGeom& f : route.fittings()) {
    if (f.segment_count == 0) continue;
    double angle = 0;
    bool arcs = true;
    for (int k = f.first_segment; k < f.first_segment + f.segment_count; ++k) {
      const network::Segment& sg = route.segments()[static_cast<size_t>(k)];
      if (sg.kind != network::Segment::Kind::kArc) arcs = false;
      angle += sg.angle_rad;
    }
    if (!arcs) continue;
    Acc a;
    a.stat.fitting = f.index;
    a.stat.angle_deg = angle * 180 / M_PI;
    a.mid = 0.5 * (f.s0 + f.s1);
    a.stat.s0_mm = std::min(a.mid, f.s0 + reach);
    a.stat.s1_mm = std::max(a.mid, f.s1 - reach);
    acc_.push_back(a);
  }
}

void BendMeter::Add(double dt_s, double s_mm, const std::array<double, 3>& u,
                    const std::array<double, 3>& c, const std::array<double, 3>& n) {
  for (Acc& a : acc_) {
    if (!first_ && last_s_ < a.stat.s0_mm && s_mm >= a.stat.s0_mm) a.have_before = true;
    if (first_ && s_mm <= a.stat.s0_mm) a.have_before = true;
    if (s_mm >= a.stat.s0_mm && s_mm <= a.stat.s1_mm && a.stat.s1_mm > a.stat.s0_mm) {
      a.stat.time_s += dt_s;
      for (int i = 0; i < 3; ++i) a.sum_u[i] += u[i] * dt_s;
    }
    if (!first_ && !a.have_mid && last_s_ < a.mid && s_mm >= a.mid) {
      const double f = (a.mid - last_s_) / (s_mm - last_s_);
      for (int i = 0; i < 3; ++i) {
        a.stat.mid_compression_mm[i] = last_c_[i] + f * (c[i] - last_c_[i]);
        a.stat.mid_normal_n[i] = last_n_[i] + f * (n[i] - last_n_[i]);
        if (a.stat.s1_mm <= a.stat.s0_mm) a.stat.mean_u_mm_s[i] = u[i];  // a short arc
      }
      a.have_mid = true;
    }
    if (a.have_before && s_mm > a.stat.s1_mm) a.stat.covered = a.have_mid;
  }
  last_s_ = s_mm, last_c_ = c, last_n_ = n;
  first_ = false;
}

std::vector<BendStat> BendMeter::Finish() const {
  std::vector<BendStat> out;
  for (const Acc& a : acc_) {
    BendStat s = a.stat;
    if (s.time_s > 0)
      for (int i = 0; i < 3; ++i) s.mean_u_mm_s[i] = a.sum_u[i] / s.time_s;
    out.push_back(s);
  }
  return out;
}

}  // namespace pipeclimb::dynamics
