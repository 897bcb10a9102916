#include "analysis/wall.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace pipeclimb::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using network::FittingType;
using network::Segment;

// Ray exit from an infinite cylinder (axis through c0 along unit w, radius r), from inside.
double CylinderExit(const Vec3& a, const Vec3& u, const Vec3& c0, const Vec3& w, double r) {
  Vec3 ap = (a - c0) - (a - c0).dot(w) * w;
  Vec3 up = u - u.dot(w) * w;
  double A = up.squaredNorm(), B = ap.dot(up), C = ap.squaredNorm() - r * r;
  if (A < 1e-18) return kInf;  // ray along the axis
  double disc = B * B - A * C;
  if (disc < 0) return kInf;
  double lam = (-B + std::sqrt(disc)) / A;
  return lam >= 0 ? lam : kInf;
}

}  // namespace

namespace {
using TorusFrame = WallModel::TorusFrame;

TorusFrame TorusOf(const Segment& seg) {
  TorusFrame T{seg.center, seg.normal0, seg.f0.t, seg.binormal, seg.radius, seg.r0};
  T.theta = seg.angle_rad;
  T.cos_th = std::cos(seg.angle_rad);
  T.sin_th = std::sin(seg.angle_rad);
  return T;
}

// First exit of the ray from the torus tube, starting inside. Newton on the implicit function
// from the exit through the tangent cylinder at the nearest core point (a few mm from the root),
// with a bracketing Illinois fallback.
double TorusExitBracketed(const TorusFrame& T, const Vec3& a, const Vec3& u) {
  double g0 = T.G(a);
  if (g0 >= 0) return 0;
  double lo = 0, glo = g0;
  double step = 0.5 * T.r;
  double hi = 0, ghi = 0;
  bool found = false;
  for (int k = 1; k <= 8; ++k) {
    hi = lo + step;
    ghi = T.G(a + hi * u);
    if (ghi > 0) {
      found = true;
      break;
    }
    lo = hi;
    glo = ghi;
  }
  if (!found) return kInf;
  int side = 0;
  for (int it = 0; it < 60; ++it) {
    double x = (lo * ghi - hi * glo) / (ghi - glo);
    double gx = T.G(a + x * u);
    if (std::abs(gx) < 1e-10 * T.r * T.r || hi - lo < 1e-10) return x;
    if (gx > 0) {
      hi = x;
      ghi = gx;
      if (side == -1) glo *= 0.5;
      side = -1;
    } else {
      lo = x;
      glo = gx;
      if (side == 1) ghi *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

double TorusExit(const TorusFrame& T, const Vec3& a, const Vec3& u) {
  const Vec3 v = a - T.c;
  const double vn = v.dot(T.n0), vt = v.dot(T.t0);
  const double pl = std::sqrt(vn * vn + vt * vt);
  if (pl < 1e-9) return TorusExitBracketed(T, a, u);
  const Vec3 radial = (vn * T.n0 + vt * T.t0) / pl;  // from the bend axis towards a
  const Vec3 core = T.c + T.R * radial;
  const Vec3 tangent = T.b.cross(radial);
  double lam = CylinderExit(a, u, core, tangent, T.r);
  if (!std::isfinite(lam)) return TorusExitBracketed(T, a, u);
  for (int it = 0; it < 12; ++it) {
    const Vec3 q = a + lam * u;
    const Vec3 w = q - T.c;
    const double wn = w.dot(T.n0), wt = w.dot(T.t0), wb = w.dot(T.b);
    const double wp = std::sqrt(wn * wn + wt * wt);
    const double rho = wp - T.R;
    const double g = rho * rho + wb * wb - T.r * T.r;
    const Vec3 grad = 2 * rho * (wn * T.n0 + wt * T.t0) / wp + 2 * wb * T.b;
    const double dg = grad.dot(u);
    if (dg <= 0) return TorusExitBracketed(T, a, u);  // not an exit: take the safe way
    const double dl = g / dg;
    lam -= dl;
    if (std::abs(dl) < 1e-10) return lam > 0 ? lam : TorusExitBracketed(T, a, u);
  }
  return TorusExitBracketed(T, a, u);
}

}  // namespace

WallModel::WallModel(const network::Route& route, const geometry::Bore* bore, WallMode mode)
    : route_(route), bore_(bore), mode_(mode) {
  for (const auto& g : route.fittings()) {
    const Segment& seg = route.segments()[g.first_segment];
    tori_.push_back(seg.kind == Segment::Kind::kArc ? TorusOf(seg) : TorusFrame{});
  }
  if (NeedsMesh(route, mode) && !bore)
    throw std::logic_error("WallModel: this route needs the bore mesh");
}

bool WallModel::IsAnalytic(const network::Fitting& f) {
  return f.type == FittingType::kPipe || f.type == FittingType::kElbow ||
         f.type == FittingType::kBend;
}

bool WallModel::NeedsMesh(const network::Route& route, WallMode mode) {
  if (mode == WallMode::kMesh) return true;
  for (const auto& f : route.network().fittings)
    if (!IsAnalytic(f)) return true;
  return false;
}

double WallModel::MeshRay(int fitting, const Vec3& a, const Vec3& u) const {
  auto hit = bore_->RayNear(a, u, fitting);
  return hit ? hit->distance_mm : kInf;
}

double WallModel::AnalyticRay(int i, const Vec3& a, const Vec3& u, int hops) const {
  const network::Fitting& f = route_.network().fittings[i];
  if (!IsAnalytic(f)) return MeshRay(i, a, u);
  const network::FittingGeom& g = route_.fittings()[i];
  const Segment& seg = route_.segments()[g.first_segment];
  const int n = static_cast<int>(route_.fittings().size());
  double lam;
  int next = i;  // where the hit point actually lies, if not in this fitting
  if (seg.kind == Segment::Kind::kLine) {
    lam = CylinderExit(a, u, seg.p0, seg.f0.t, seg.r0);
    if (!std::isfinite(lam)) return lam;
    double h = (a + lam * u - seg.p0).dot(seg.f0.t);
    if (h < -1e-9) next = i - 1;
    if (h > seg.length + 1e-9) next = i + 1;
  } else {
    const TorusFrame& T = tori_[i];
    lam = TorusExit(T, a, u);
    if (!std::isfinite(lam)) return lam;
    next = i + T.Side(a + lam * u);
  }
  if (next == i || next < 0 || next >= n || hops >= 2) return lam;
  return AnalyticRay(next, a, u, hops + 1);
}

double WallModel::Ray(const Vec3& a, const Vec3& u, double s) const {
  const int seg = route_.SegmentAt(std::clamp(s, 0.0, route_.length()));
  const int fitting = route_.segments()[seg].fitting;
  if (mode_ == WallMode::kMesh) return MeshRay(fitting, a, u);
  return AnalyticRay(fitting, a, u, 0);
}

double WallModel::Clearance(const Vec3& q, double s) const {
  const int seg = route_.SegmentAt(std::clamp(s, 0.0, route_.length()));
  const int fitting = route_.segments()[seg].fitting;
  const int n = static_cast<int>(route_.fittings().size());
  if (mode_ == WallMode::kMesh) return bore_->DistanceNear(q, fitting);
  // The union of tubes: inside it, the distance to the wall is the largest r - core distance.
  double best = -kInf;
  // Neighbours matter only within a bore radius of the joint.
  const network::FittingGeom& g = route_.fittings()[fitting];
  const double reach = 2 * route_.joints()[fitting].bore_radius;
  const int first = s - g.s0 < reach ? std::max(0, fitting - 1) : fitting;
  const int last = g.s1 - s < reach ? std::min(n - 1, fitting + 1) : fitting;
  for (int i = first; i <= last; ++i) {
    const network::Fitting& f = route_.network().fittings[i];
    if (!IsAnalytic(f)) {
      if (!bore_) continue;
      best = std::max(best, bore_->DistanceNear(q, i));
      continue;
    }
    const Segment& sg = route_.segments()[route_.fittings()[i].first_segment];
    double core;
    if (sg.kind == Segment::Kind::kLine) {
      double h = std::clamp((q - sg.p0).dot(sg.f0.t), 0.0, sg.length);
      core = (q - (sg.p0 + h * sg.f0.t)).norm();
    } else {
      const TorusFrame& T = tori_[i];
      if (T.Side(q) == 0) {
        core = T.CoreDistance(q);
      } else {  // nearest end of the arc
        network::Pose e0 = network::SegmentPose(sg, 0), e1 = network::SegmentPose(sg, sg.length);
        core = std::min((q - e0.p).norm(), (q - e1.p).norm());
      }
    }
    best = std::max(best, sg.r0 - core);
  }
  return best;
}

}  // namespace pipeclimb::analysis
