#include "verdicts/sections.h"

#include <algorithm>

namespace pipeclimb::verdicts::detail {

using network::FittingType;
using network::Segment;
using network::Vec3;

SectionKey GeometryKey(const network::Route& route, double s0, double s1, double x_lo, double x_hi,
                       const std::vector<double>& ev, size_t k0, size_t k1, double end_s) {
  SectionKey key;
  const network::Frame F = route.At(s0).f;
  auto local = [&](const Vec3& w) {
    key.v.push_back(F.t.dot(w));
    key.v.push_back(F.e1.dot(w));
    key.v.push_back(F.e2.dot(w));
  };
  local(Vec3::UnitZ());
  const double lo = std::max(0.0, s0 + x_lo - 1), hi = std::min(route.length(), s1 + x_hi + 1);
  key.v.push_back(s1 - s0);
  key.v.push_back(end_s - s0 < hi - s0 ? end_s - s0 : -1);
  key.v.push_back(lo - s0);
  key.v.push_back(hi - s0);
  for (size_t j = k0; j <= k1; ++j) key.v.push_back(ev[j] - s0);
  const auto& fits = route.network().fittings;
  for (int i = route.SegmentAt(lo); i < static_cast<int>(route.segments().size()); ++i) {
    const Segment& sg = route.segments()[i];
    if (sg.s0 > hi) break;
    const FittingType t = fits[sg.fitting].type();
    if (t != FittingType::kPipe && t != FittingType::kElbow && t != FittingType::kBend)
      return key;  // only pipes and bends are compared
    const bool arc = sg.kind == Segment::Kind::kArc;
    key.v.push_back(arc ? 1 : 0);
    // A straight's extent within the reach; a bend whole.
    key.v.push_back((arc ? sg.s0 : std::max(sg.s0, lo)) - s0);
    key.v.push_back((arc ? sg.s0 + sg.length : std::min(sg.s0 + sg.length, hi)) - s0);
    key.v.push_back(sg.r0);
    key.v.push_back(sg.r1);
    key.v.push_back(arc ? sg.radius : 0);
    key.v.push_back(arc ? sg.angle_rad : 0);
    local(sg.f0.t);
    local(sg.f0.e1);
    if (arc) local(sg.normal0);
  }
  key.valid = true;
  return key;
}

}  // namespace pipeclimb::verdicts::detail
