// Wall distances for the suspension model (docs/model.md §6): from a point on the robot's axis
// along a module direction to the bore, and from a chassis point to the nearest wall.
//
// Two ways: analytic for every fitting (cylinders, tori, frusta, the cap's head, a tee as the
// union of its run's and its branch's cylinders), exact to rounding; and ray casts on the CGAL
// bore mesh. kAuto is the analytic way; kMesh the mesh everywhere (`--wall mesh`, and the tests'
// independent check of the analytic walls). Units: mm.
#pragma once

#include <cmath>
#include <vector>

#include "geometry/bore.h"
#include "network/route.h"

namespace pipeclimb::mechanics {

using network::Vec3;

enum class WallMode { kAuto, kMesh };

class WallModel {
 public:
  /// `bore` may be null when every fitting is analytic and the mode is kAuto.
  WallModel(const network::Route& route, const geometry::Bore* bore, WallMode mode);

  /// Does this mode need the bore mesh? (Only kMesh: every fitting has a closed form.)
  static bool NeedsMesh(WallMode mode) { return mode == WallMode::kMesh; }
  /// Does this model query the mesh (so it must stay on one thread)?
  bool UsesMesh() const { return bore_ != nullptr && NeedsMesh(mode_); }

  /// Distance from `a` along unit `u` to the wall; `s` is the route position of `a` (it picks the
  /// fitting). +infinity when the ray meets no wall (an opening).
  double Ray(const Vec3& a, const Vec3& u, double s) const { return RayIn(FittingAt(s), a, u); }
  /// The fitting whose wall a ray from route position s starts in (for RayIn).
  int FittingAt(double s) const;
  /// Ray() with the fitting found once (every ray from one roller of one pose starts in it).
  double RayIn(int fitting, const Vec3& a, const Vec3& u) const;
  /// Distance from `q`, inside the bore near route position `s`, to the nearest wall.
  double Clearance(const Vec3& q, double s) const;

 public:
  /// An arc's torus: centre, its start's inward normal n0 and tangent t0, axis b, radii.
  struct TorusFrame {
    Vec3 c, n0, t0, b;
    double R, r;
    // Implicit function: < 0 inside the tube.
    double G(const Vec3& q) const {
      Vec3 v = q - c;
      double vn = v.dot(n0), vt = v.dot(t0), vb = v.dot(b);
      double rho = std::sqrt(vn * vn + vt * vt) - R;
      return rho * rho + vb * vb - r * r;
    }
    double cos_th = 1, sin_th = 0, theta = 0;  // arc angle
    // Where q lies along the arc: -1 before its start, 0 within, +1 after its end. Half-plane
    // tests (no atan2) for angles up to 180°.
    int Side(const Vec3& q) const {
      Vec3 v = q - c;
      double x = -v.dot(n0), y = v.dot(t0);
      if (y >= -1e-12 * R && x * sin_th - y * cos_th >= -1e-12 * R) return 0;
      double phi = std::atan2(y, x);  // out of range: which end is nearer
      if (phi < 0) phi += 2 * M_PI;
      return phi - theta < 2 * M_PI - phi ? 1 : -1;
    }
    double CoreDistance(const Vec3& q) const {
      Vec3 v = q - c;
      double vn = v.dot(n0), vt = v.dot(t0), vb = v.dot(b);
      double rho = std::sqrt(vn * vn + vt * vt) - R;
      return std::sqrt(rho * rho + vb * vb);
    }
  };

 private:
  double AnalyticRay(int fitting, const Vec3& a, const Vec3& u, int hops) const;
  double MeshRay(int fitting, const Vec3& a, const Vec3& u) const;
  const network::Route& route_;
  const geometry::Bore* bore_;
  WallMode mode_;
  std::vector<TorusFrame> tori_;  ///< by fitting (unused for lines)
};

}  // namespace pipeclimb::mechanics
