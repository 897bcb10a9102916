#include "mechanics/wall.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/errors.h"

namespace pipeclimb::mechanics {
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

// A reducer's bore: cross-sections normal to the axis w are circles whose centre moves linearly
// by `shift` along unit `f` (eccentric) and whose radius goes linearly from r0 to r1 over L.
struct Frustum {
  Vec3 p0, w, f;
  double L, r0, r1, shift;
  double Radius(double h) const { return r0 + (r1 - r0) * h / L; }
  Vec3 CrossOffset(const Vec3& q, double* h_out) const {  // q's offset from the section centre
    const Vec3 v = q - p0;
    const double h = v.dot(w);
    *h_out = h;
    return v - h * w - (h / L) * shift * f;
  }
};

// Ray exit from the frustum's (infinite) surface, from inside: |y0 + l y1| = rho0 + l rho1.
double FrustumExit(const Frustum& F, const Vec3& a, const Vec3& u) {
  double ha;
  const Vec3 y0 = F.CrossOffset(a, &ha);
  const double ut = u.dot(F.w);
  const Vec3 y1 = u - ut * F.w - (ut / F.L) * F.shift * F.f;
  const double k = (F.r1 - F.r0) / F.L;
  const double rho0 = F.Radius(ha), rho1 = k * ut;
  const double A = y1.squaredNorm() - rho1 * rho1, B = y0.dot(y1) - rho0 * rho1,
               C = y0.squaredNorm() - rho0 * rho0;
  double best = kInf;
  auto take = [&](double l) {
    if (l >= 0 && rho0 + l * rho1 > 0 && l < best) best = l;
  };
  if (std::abs(A) < 1e-14) {
    if (std::abs(B) > 1e-300) take(-C / (2 * B));
    return best;
  }
  const double disc = B * B - A * C;
  if (disc < 0) return kInf;
  const double sq = std::sqrt(disc);
  // The exit is where |y| - rho turns positive: the root with a positive slope.
  for (double l : {(-B - sq) / A, (-B + sq) / A})
    if (A * l + B >= 0) take(l);
  return best;
}

// Ray interval [l0, l1] inside a finite cylinder (axis from c along unit w, 0 <= h <= M, radius
// r); false when the ray misses it. `through_end`: it leaves through the end h = M.
bool FiniteCylinderInterval(const Vec3& a, const Vec3& u, const Vec3& c, const Vec3& w, double M,
                            double r, double* l0, double* l1, bool* through_end) {
  *through_end = false;
  const Vec3 ap = (a - c) - (a - c).dot(w) * w;
  const Vec3 up = u - u.dot(w) * w;
  const double A = up.squaredNorm(), B = ap.dot(up), C = ap.squaredNorm() - r * r;
  double lo = -kInf, hi = kInf;
  if (A < 1e-18) {
    if (C > 0) return false;
  } else {
    const double disc = B * B - A * C;
    if (disc < 0) return false;
    const double sq = std::sqrt(disc);
    lo = (-B - sq) / A;
    hi = (-B + sq) / A;
  }
  const double ha = (a - c).dot(w), ut = u.dot(w);
  if (std::abs(ut) < 1e-15) {
    if (ha < 0 || ha > M) return false;
  } else {
    double t0 = (0 - ha) / ut, t1 = (M - ha) / ut;
    const bool end_last = t1 > t0;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    if (t1 < hi) {
      hi = t1;
      *through_end = end_last;
    }
  }
  if (lo > hi) return false;
  *l0 = lo;
  *l1 = hi;
  return true;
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
  PC_DEMAND(!NeedsMesh(mode) || bore, "a bore mesh for the mesh mode");
}

namespace {
Frustum FrustumOf(const network::Fitting& f, const Segment& seg) {
  // Centres move along seg.dir while the sections stay normal to the pipe axis f0.t.
  const Vec3 w = seg.f0.t;
  const Vec3 chord = seg.length * seg.dir;
  const double L = chord.dot(w);
  const Vec3 lateral = chord - L * w;
  const double shift = lateral.norm();
  (void)f;
  return {seg.p0, w,    shift > 1e-12 ? Vec3(lateral / shift) : Vec3::Zero(), L, seg.r0,
          seg.r1, shift};
}
}  // namespace

namespace {
// A tee followed into its branch: the run from the inlet p0 through the centre to its dead end
// (2C along the run, an opening: the line goes on there off the route) and the branch stub from
// the centre to the outlet (M, where the route goes on). The union of two convex pieces.
struct BranchTee {
  Vec3 p0, run, c, branch;
  double run_len, r_run, M, r_b;
};

BranchTee BranchTeeOf(const network::Fitting& f, const network::FittingGeom& g, double r_run) {
  const network::Tee& tee = *f.get<network::Tee>();
  return {g.tee_center - tee.center_to_end_mm * g.run_dir,
          g.run_dir,
          g.tee_center,
          g.branch_dir,
          2 * tee.center_to_end_mm,
          r_run,
          tee.outlet_mm,
          tee.branch.bore_radius_mm()};
}

// Distance from q to a cylinder's lateral wall between heights h0 and h1 along unit w from o,
// radius r, in q's meridian plane.
double MeridianDistance(const Vec3& q, const Vec3& o, const Vec3& w, double h0, double h1,
                        double r) {
  const Vec3 v = q - o;
  const double h = v.dot(w), rho = (v - h * w).norm();
  return std::hypot(h - std::clamp(h, h0, std::max(h0, h1)), rho - r);
}

// Lower bound of the distance from q to the tee's wall: the larger of the distances to the
// lateral walls of the pieces q is in (each exact inside its piece; the union's wall is no nearer).
double BranchTeeClearance(const BranchTee& T, const Vec3& q) {
  double best = -kInf;
  auto piece = [&](const Vec3& o, const Vec3& w, double len, double r) {
    const Vec3 v = q - o;
    const double h = v.dot(w);
    const double core = (v - std::clamp(h, 0.0, len) * w).norm();
    best = std::max(best, r - core);
  };
  piece(T.p0, T.run, T.run_len, T.r_run);
  piece(T.c, T.branch, T.M, T.r_b);
  return best;
}
}  // namespace

double WallModel::MeshRay(int fitting, const Vec3& a, const Vec3& u) const {
  auto hit = bore_->RayNear(a, u, fitting);
  return hit ? hit->distance_mm : kInf;
}

double WallModel::AnalyticRay(int i, const Vec3& a, const Vec3& u, int hops) const {
  const network::Fitting& f = route_.network().fittings[i];
  const network::FittingGeom& g = route_.fittings()[i];
  const Segment& seg = route_.segments()[g.first_segment];
  const int n = static_cast<int>(route_.fittings().size());
  double lam;
  int next = i;  // where the hit point actually lies, if not in this fitting
  if (f.type() == FittingType::kReducer) {
    const Frustum F = FrustumOf(f, seg);
    lam = FrustumExit(F, a, u);
    if (!std::isfinite(lam)) return lam;
    double h = (a + lam * u - seg.p0).dot(F.w);
    if (h < -1e-9) next = i - 1;
    if (h > F.L + 1e-9) next = i + 1;
  } else if (f.type() == FittingType::kCap) {
    // A straight flange, then the 2:1 semi-ellipsoidal head of depth r/2 (as the mesh has it).
    const double r = seg.r0, A = 0.5 * r, flange = f.run_mm() - A;
    const Vec3 w = seg.f0.t, head0 = seg.p0 + flange * w;
    lam = CylinderExit(a, u, seg.p0, w, r);
    const double h = std::isfinite(lam) ? (a + lam * u - seg.p0).dot(w) : kInf;
    if (h < -1e-9) {
      next = i - 1;
    } else if (h > flange) {
      const Vec3 v = a - head0;
      const double az = v.dot(w), uz = u.dot(w);
      const Vec3 ap = v - az * w, up = u - uz * w;
      const double qa = uz * uz / (A * A) + up.squaredNorm() / (r * r);
      const double qb = az * uz / (A * A) + ap.dot(up) / (r * r);
      const double qc = az * az / (A * A) + ap.squaredNorm() / (r * r) - 1;
      const double disc = qb * qb - qa * qc;
      if (disc >= 0 && qa > 1e-300) {
        const double le = (-qb + std::sqrt(disc)) / qa;
        if (le >= 0 && az + le * uz >= -1e-9) lam = le;
      }
    }
    if (!std::isfinite(lam)) return lam;
  } else if (f.IntoBranch()) {
    // The ray's intervals in the run (open towards the inlet: a ray from the fitting before comes
    // on along it) and in the branch stub (open beyond the outlet likewise); the exit is the end
    // of the union's interval that holds the ray's start. Out through the run's dead end is an
    // opening (+inf), as on the mesh; beyond the inlet or the outlet the fitting there goes on.
    const BranchTee T = BranchTeeOf(f, g, seg.r0);
    constexpr double kOpen = 1e9;  // mm: an end that the next fitting continues
    double r0, r1, b0, b1;
    bool end_r, end_b;
    const bool in_r = FiniteCylinderInterval(a, u, T.p0 - kOpen * T.run, T.run, kOpen + T.run_len,
                                             T.r_run, &r0, &r1, &end_r);
    const bool in_b =
        FiniteCylinderInterval(a, u, T.c, T.branch, T.M + kOpen, T.r_b, &b0, &b1, &end_b);
    const double eps = 1e-9;
    int piece = 0;  // 1 run, 2 branch
    if (in_r && r0 <= eps && r1 > 0) piece = 1, lam = r1;
    if (in_b && b0 <= eps && b1 > 0 && (piece == 0 || b1 > lam)) piece = 2, lam = b1;
    if (piece == 0) return 0;      // outside the bore (rounding at its wall)
    for (int k = 0; k < 2; ++k) {  // two convex pieces: at most one hand-over each way
      if (piece == 1 && in_b && b0 <= lam + eps && b1 > lam) {
        piece = 2, lam = b1;
      } else if (piece == 2 && in_r && r0 <= lam + eps && r1 > lam) {
        piece = 1, lam = r1;
      }
    }
    const Vec3 q = a + lam * u;
    if (piece == 1) {
      const double h = (q - T.p0).dot(T.run);
      if (h > T.run_len - eps) return kInf;  // out through the dead end
      if (h < -eps) next = i - 1;
    } else if ((q - T.c).dot(T.branch) > T.M + eps) {
      next = i + 1;
    }
  } else if (seg.kind == Segment::Kind::kLine) {
    lam = CylinderExit(a, u, seg.p0, seg.f0.t, seg.r0);
    if (!std::isfinite(lam)) return lam;
    if (const network::Tee* tee = f.get<network::Tee>()) {
      // The run and the branch stub: a union of two convex pieces, so the exit is the later end
      // of the overlapping intervals. Out through the branch's outlet is an opening (+inf), as
      // on the mesh, where the branch goes on off the route.
      double b0, b1;
      bool through_end;
      if (FiniteCylinderInterval(a, u, g.tee_center, g.branch_dir, tee->outlet_mm,
                                 tee->branch.bore_radius_mm(), &b0, &b1, &through_end) &&
          b0 <= lam + 1e-9 && b1 > lam)
        return through_end ? kInf : b1;
    }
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

int WallModel::FittingAt(double s) const {
  const int seg = route_.SegmentAt(std::clamp(s, 0.0, route_.length()));
  return route_.segments()[seg].fitting;
}

double WallModel::RayIn(int fitting, const Vec3& a, const Vec3& u) const {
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
  // Where the bore changes size (a reducer here or next door), the tubes no longer overlap as
  // equal ones do: the nearest wall is the nearest of the pieces' finite walls, each measured in
  // its meridian plane (exact for cylinders and cones; a lower bound for an eccentric reducer).
  bool sizes_change = false;
  for (int i = first; i <= last; ++i) {
    const FittingType t = route_.network().fittings[i].type();
    sizes_change = sizes_change || t == FittingType::kReducer || t == FittingType::kCap;
  }
  if (sizes_change) {
    double d = kInf;
    for (int i = first; i <= last; ++i) {
      const network::Fitting& f = route_.network().fittings[i];
      const Segment& sg = route_.segments()[route_.fittings()[i].first_segment];
      if (f.IntoBranch()) {
        // The run's wall and the branch's from where it leaves the run's (meridian distances;
        // the run's hole only moves the wall away).
        const BranchTee T = BranchTeeOf(f, route_.fittings()[i], sg.r0);
        const double base = std::sqrt(std::max(0.0, T.r_run * T.r_run - T.r_b * T.r_b));
        d = std::min({d, MeridianDistance(q, T.p0, T.run, 0, T.run_len, T.r_run),
                      MeridianDistance(q, T.c, T.branch, base, T.M, T.r_b)});
        continue;
      }
      if (sg.kind == Segment::Kind::kArc) {
        const TorusFrame& T = tori_[i];
        if (T.Side(q) == 0) {
          d = std::min(d, std::abs(sg.r0 - T.CoreDistance(q)));
        } else {  // the nearer end ring
          for (double u : {0.0, sg.length}) {
            network::Pose e = network::SegmentPose(sg, u);
            const Vec3 v = q - e.p;
            const double ax = v.dot(e.f.t), rho = (v - ax * e.f.t).norm();
            d = std::min(d, std::hypot(ax, rho - sg.r0));
          }
        }
        continue;
      }
      if (f.type() == FittingType::kCap) {
        // The flange's wall, and a lower bound for the head: inside the ellipsoid at level
        // F < 1 the surface is at least (1 - sqrt F) x the shorter semi-axis (r/2) away.
        const double r = sg.r0, A = 0.5 * r, flange = f.run_mm() - A;
        const Vec3 w = sg.f0.t, v = q - sg.p0;
        const double h = v.dot(w), rho = (v - h * w).norm();
        const Eigen::Vector2d p(h, rho), w0(0, r), w1(std::max(flange, 0.0), r);
        const Eigen::Vector2d e = w1 - w0;
        const double t =
            e.squaredNorm() > 0 ? std::clamp((p - w0).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0;
        d = std::min(d, (p - (w0 + t * e)).norm());
        const double hz = h - flange;
        const double F = hz * hz / (A * A) + rho * rho / (r * r);
        d = std::min(d, hz < 0 ? -hz : (F < 1 ? (1 - std::sqrt(F)) * A : 0.0));
        continue;
      }
      // Line pieces: pipes, tees (the run; the branch's walls lie beyond it), reducers.
      Frustum F = f.type() == FittingType::kReducer
                      ? FrustumOf(f, sg)
                      : Frustum{sg.p0, sg.f0.t, Vec3::Zero(), sg.length, sg.r0, sg.r0, 0};
      double h;
      const double rho = F.CrossOffset(q, &h).norm();
      if (F.shift > 0) {
        // Eccentric: the gap in the cross-section times the cosine of the steepest wall.
        const double hc = std::clamp(h, 0.0, F.L);
        const Vec3 y = (q - F.p0) - hc * F.w - (hc / F.L) * F.shift * F.f;
        const double slope = (std::abs(F.r1 - F.r0) + F.shift) / F.L;
        d = std::min(d, std::hypot(h - hc, F.Radius(hc) - y.norm()) / std::sqrt(1 + slope * slope));
        continue;
      }
      // Meridian-plane distance from (h, rho) to the wall's segment (0, r0)-(L, r1).
      const Eigen::Vector2d p(h, rho), w0(0, F.r0), w1(F.L, F.r1);
      const Eigen::Vector2d e = w1 - w0;
      const double t = std::clamp((p - w0).dot(e) / e.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (p - (w0 + t * e)).norm());
    }
    return d;
  }
  for (int i = first; i <= last; ++i) {
    const network::Fitting& f = route_.network().fittings[i];
    const network::FittingGeom& gi = route_.fittings()[i];
    const Segment& sg = route_.segments()[gi.first_segment];
    if (f.IntoBranch()) {
      best = std::max(best, BranchTeeClearance(BranchTeeOf(f, gi, sg.r0), q));
      continue;
    }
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

}  // namespace pipeclimb::mechanics
