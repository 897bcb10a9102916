#include "network/route.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include "core/format.h"
#include "core/limits.h"
#include "core/units.h"

namespace pipeclimb::network {
namespace {

std::string FmtFixed(double v) { return format::Fixed(v, 1); }
std::string FmtVec(const Vec3& v) {
  auto r = [](double x) { return format::Sig(std::abs(x) < 5e-7 ? 0.0 : x, 6); };
  return "[" + r(v.x()) + ", " + r(v.y()) + ", " + r(v.z()) + "]";
}

Frame Rotate(const Eigen::Matrix3d& q, const Frame& f) { return {q * f.t, q * f.e1, q * f.e2}; }

// Rotation taking unit vector a to unit vector c about a x c (identity when parallel).
Eigen::Matrix3d MinimalRotation(const Vec3& a, const Vec3& c) {
  Vec3 axis = a.cross(c);
  double sin_a = axis.norm();
  double cos_a = a.dot(c);
  if (sin_a < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(std::atan2(sin_a, cos_a), axis / sin_a).toRotationMatrix();
}

Frame InitialFrame(const Vec3& t) {
  // Any perpendicular: the final roll reference is set once the whole route is known.
  Vec3 helper = std::abs(t.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  Vec3 e1 = (helper - helper.dot(t) * t).normalized();
  return {t, e1, t.cross(e1)};
}

// Component of v perpendicular to t, or a located error when v is (nearly) parallel to t.
Vec3 Perpendicular(const Network& net, const Fitting& f, const Vec3& v, const Vec3& t,
                   SourceLoc loc, const std::string& field) {
  Vec3 perp = v - v.dot(t) * t;
  if (perp.norm() < 1e-6 * v.norm())
    throw InputError(net.file, loc, "route[" + std::to_string(f.index) + "]." + field,
                     FmtVec(v) + " is parallel to the route direction " + FmtVec(t) +
                         " there; give a direction with a component across the pipe");
  return perp.normalized();
}

// Do two disks (centre, unit normal, radius) in 3-D intersect?
bool DisksIntersect(const Vec3& c1, const Vec3& n1, double r1, const Vec3& c2, const Vec3& n2,
                    double r2) {
  Vec3 d = n1.cross(n2);
  double dn = d.norm();
  if (dn < 1e-9) {  // parallel planes: only coplanar disks can meet
    if (std::abs(n1.dot(c2 - c1)) > 1e-6) return false;
    return (c2 - c1).norm() < r1 + r2;
  }
  d /= dn;
  // A point on both planes: x = a n1 + b n2 with n1.x = n1.c1, n2.x = n2.c2.
  double h1 = n1.dot(c1), h2 = n2.dot(c2), k = n1.dot(n2);
  double det = 1 - k * k;
  Vec3 x0 = ((h1 - k * h2) / det) * n1 + ((h2 - k * h1) / det) * n2;
  auto interval = [&](const Vec3& c, double r, double& lo, double& hi) {
    double t = d.dot(c - x0);
    Vec3 foot = x0 + t * d;
    double dist2 = (c - foot).squaredNorm();
    if (dist2 >= r * r) return false;
    double h = std::sqrt(r * r - dist2);
    lo = t - h;
    hi = t + h;
    return true;
  };
  double lo1, hi1, lo2, hi2;
  if (!interval(c1, r1, lo1, hi1) || !interval(c2, r2, lo2, hi2)) return false;
  return lo1 < hi2 && lo2 < hi1;
}

struct DiskSample {
  Vec3 p, n;
  double r_outer, r_bore;
  int fitting;
  double s;  // arc length (a branch stub: its tee's centre)
};

// Cross-section disks along the whole route, including tee branch stubs.
std::vector<DiskSample> SampleDisks(const Route& route) {
  const Network& net = route.network();
  double r_min = 1e300;
  for (const auto& f : net.fittings) r_min = std::min(r_min, f.pipe.outer_radius_mm());
  // Every half of the smallest radius (at least 1 mm), and at most ~4 million disks on any route:
  // the check stays bounded in time and memory (a 1 km pipe of 1 mm bore would need 2e6).
  const double step = std::max({0.5 * r_min, 1.0, route.length() / 4e6});
  std::vector<DiskSample> out;
  for (const auto& seg : route.segments()) {
    const Fitting& f = net.fittings[seg.fitting];
    int n = std::max(1, static_cast<int>(std::ceil(seg.length / step)));
    for (int i = 0; i <= n; ++i) {
      double u = seg.length * i / n;
      Pose pose = SegmentPose(seg, u);
      double w = seg.length > 0 ? u / seg.length : 0;
      double ro = (1 - w) * f.pipe.outer_radius_mm() + w * f.pipe_out.outer_radius_mm();
      if (f.type() == FittingType::kTee) ro = f.pipe.outer_radius_mm();
      out.push_back({pose.p, pose.f.t, ro, pose.bore_radius, seg.fitting, seg.s0 + u});
    }
  }
  for (const auto& g : route.fittings()) {
    const Fitting& f = net.fittings[g.index];
    const Tee* tee = f.get<Tee>();
    if (!tee || tee->follow_branch) continue;
    double d0 = f.pipe.outer_radius_mm();
    int n = std::max(1, static_cast<int>(std::ceil((tee->outlet_mm - d0) / step)));
    for (int i = 0; i <= n; ++i) {
      double d = d0 + (tee->outlet_mm - d0) * i / n;
      out.push_back({g.tee_center + d * g.branch_dir, g.branch_dir, tee->branch.outer_radius_mm(),
                     tee->branch.bore_radius_mm(), g.index, g.s0 + tee->center_to_end_mm});
    }
  }
  return out;
}

}  // namespace

Pose SegmentPose(const Segment& seg, double u) {
  Pose pose;
  pose.s = seg.s0 + u;
  pose.fitting = seg.fitting;
  double w = seg.length > 0 ? u / seg.length : 0.0;
  pose.bore_radius = (1 - w) * seg.r0 + w * seg.r1;
  if (seg.kind == Segment::Kind::kLine) {
    pose.p = seg.p0 + u * seg.dir;
    pose.f = seg.f0;
  } else {
    Eigen::Matrix3d q = Eigen::AngleAxisd(u / seg.radius, seg.binormal).toRotationMatrix();
    pose.f = Rotate(q, seg.f0);
    pose.normal = q * seg.normal0;
    pose.p = seg.center - seg.radius * pose.normal;
    pose.curvature = 1.0 / seg.radius;
  }
  return pose;
}

Route::Route(Network net) : net_(std::move(net)) {
  Build();
  CheckSelfIntersection();
}

void Route::Build() {
  Vec3 p = net_.start_point;
  Frame F = InitialFrame(net_.start_direction);
  double s = 0;
  joints_.push_back({0, p, F, net_.fittings.front().pipe.bore_radius_mm()});

  auto add_line = [&](int fit, double len, double r0, double r1, const Vec3* dir = nullptr) {
    Segment seg;
    seg.kind = Segment::Kind::kLine;
    seg.fitting = fit;
    seg.s0 = s;
    seg.length = len;
    seg.p0 = p;
    seg.f0 = F;
    seg.r0 = r0;
    seg.r1 = r1;
    seg.dir = dir ? *dir : F.t;
    segments_.push_back(seg);
    p += len * seg.dir;
    s += len;
  };

  for (const Fitting& f : net_.fittings) {
    FittingGeom g;
    g.index = f.index;
    g.s0 = s;
    g.first_segment = static_cast<int>(segments_.size());
    const double r_in = f.pipe.bore_radius_mm(), r_out = f.pipe_out.bore_radius_mm();
    switch (f.type()) {
      case FittingType::kPipe:
      case FittingType::kCap:
        add_line(f.index, f.run_mm(), r_in, r_in);
        break;
      case FittingType::kElbow:
      case FittingType::kBend: {
        const Arc& arc = *f.arc();
        Vec3 n = Perpendicular(net_, f, arc.toward, F.t, arc.toward_loc, "toward");
        Segment seg;
        seg.kind = Segment::Kind::kArc;
        seg.fitting = f.index;
        seg.s0 = s;
        seg.radius = arc.radius_mm;
        seg.angle_rad = units::Rad(arc.angle_deg);
        seg.length = seg.radius * seg.angle_rad;
        seg.p0 = p;
        seg.f0 = F;
        seg.r0 = seg.r1 = r_in;
        seg.normal0 = n;
        seg.binormal = F.t.cross(n).normalized();
        seg.center = p + seg.radius * n;
        segments_.push_back(seg);
        Pose end = SegmentPose(seg, seg.length);
        p = end.p;
        F = end.f;
        s += seg.length;
        break;
      }
      case FittingType::kReducer: {
        const Reducer& rd = *f.get<Reducer>();
        if (!rd.eccentric) {
          add_line(f.index, rd.length_mm, r_in, r_out);
          break;
        }
        // The flat side stays in line: circle centres move by (r_in - r_out) towards `flat`.
        Vec3 flat = Perpendicular(net_, f, rd.flat, F.t, rd.flat_loc, "flat");
        const double shift =
            rd.offset_mm ? (r_in >= r_out ? *rd.offset_mm : -*rd.offset_mm) : r_in - r_out;
        Vec3 chord = rd.length_mm * F.t + shift * flat;
        const Vec3 dir = chord.normalized();
        add_line(f.index, chord.norm(), r_in, r_out, &dir);
        break;
      }
      case FittingType::kTee: {
        const Tee& tee = *f.get<Tee>();
        Vec3 b = Perpendicular(net_, f, tee.branch_toward, F.t, tee.branch_loc, "branch_toward");
        g.tee_center = p + tee.center_to_end_mm * F.t;
        g.branch_dir = b;
        g.run_dir = F.t;
        if (!tee.follow_branch) {
          add_line(f.index, 2 * tee.center_to_end_mm, r_in, r_in);
        } else {
          add_line(f.index, tee.center_to_end_mm, r_in, r_in);
          F = Rotate(MinimalRotation(F.t, b), F);
          add_line(f.index, tee.outlet_mm, tee.branch.bore_radius_mm(),
                   tee.branch.bore_radius_mm());
        }
        break;
      }
    }
    g.segment_count = static_cast<int>(segments_.size()) - g.first_segment;
    g.s1 = s;
    // Every point of the route within the coordinate limit, not only the start.
    const double outlet = f.get<Tee>() ? f.get<Tee>()->outlet_mm : 0.0;
    for (const Vec3& q : {p, Vec3(g.tee_center + outlet * g.branch_dir)})
      if (q.cwiseAbs().maxCoeff() > limits::kMaxCoordinateMm)
        throw InputError(net_.file, f.loc, "route[" + std::to_string(f.index) + "]",
                         "reaches " + FmtVec(q) +
                             " mm, beyond the allowed range [-1e8, 1e8] mm "
                             "of every co-ordinate");
    fittings_.push_back(g);
    joints_.push_back({s, p, F, r_out});
  }
  length_ = s;

  // Roll reference (docs/model.md §2): mu = 0 puts module A on the intrados of the first bend.
  Vec3 ref_local;  // (e1, e2) coordinates of the reference at the segment where it is defined
  auto first_arc = std::find_if(segments_.begin(), segments_.end(),
                                [](const Segment& sg) { return sg.kind == Segment::Kind::kArc; });
  if (first_arc != segments_.end()) {
    ref_local = {0, first_arc->normal0.dot(first_arc->f0.e1),
                 first_arc->normal0.dot(first_arc->f0.e2)};
    mu_reference_ = "inward normal of the first bend (route[" + std::to_string(first_arc->fitting) +
                    "]), carried back to the start";
  } else {
    Vec3 up;
    if (net_.start_up) {
      up = *net_.start_up;
      mu_reference_ = "start.up " + FmtVec(up);
    } else {
      const Vec3& t = joints_.front().f.t;
      up = std::abs(t.z()) < 0.999 ? Vec3::UnitZ() : Vec3::UnitX();
      mu_reference_ = std::string("no bend and no start.up: ") +
                      (std::abs(t.z()) < 0.999 ? "+z (up)" : "+x") + " across the start";
    }
    const Frame& f0 = joints_.front().f;
    ref_local = {0, up.dot(f0.e1), up.dot(f0.e2)};
  }
  const double alpha = std::atan2(ref_local.z(), ref_local.y());
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  auto reroll = [&](Frame& fr) {
    Vec3 e1 = ca * fr.e1 + sa * fr.e2;
    fr.e1 = e1.normalized();
    fr.e2 = fr.t.cross(fr.e1).normalized();
  };
  for (auto& sg : segments_) reroll(sg.f0);
  for (auto& j : joints_) reroll(j.f);
}

int Route::SegmentAt(double s) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), s,
                             [](double v, const Segment& sg) { return v < sg.s0; });
  int i = static_cast<int>(it - segments_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(segments_.size()) - 1);
}

Pose Route::At(double s) const {
  s = std::clamp(s, 0.0, length_);
  int i = SegmentAt(s);
  const Segment& seg = segments_[i];
  Pose pose = SegmentPose(seg, std::clamp(s - seg.s0, 0.0, seg.length));
  pose.segment = i;
  return pose;
}

std::pair<Vec3, Vec3> Route::Bounds() const {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const DiskSample& d : SampleDisks(*this)) {
    for (int k = 0; k < 3; ++k) {
      double ext = d.r_bore * std::sqrt(std::max(0.0, 1 - d.n[k] * d.n[k]));
      lo[k] = std::min(lo[k], d.p[k] - ext);
      hi[k] = std::max(hi[k], d.p[k] + ext);
    }
  }
  return {lo, hi};
}

void Route::CheckSelfIntersection() const {
  std::vector<DiskSample> disks = SampleDisks(*this);
  double r_max = 0;
  for (const auto& d : disks) r_max = std::max(r_max, d.r_outer);
  const double cell = 2 * r_max;
  struct Key {
    long x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return static_cast<size_t>(k.x * 73856093L ^ k.y * 19349663L ^ k.z * 83492791L);
    }
  };
  auto key_of = [&](const Vec3& p) {
    return Key{static_cast<long>(std::floor(p.x() / cell)),
               static_cast<long>(std::floor(p.y() / cell)),
               static_cast<long>(std::floor(p.z() / cell))};
  };
  std::unordered_map<Key, std::vector<int>, KeyHash> grid;
  for (int i = 0; i < static_cast<int>(disks.size()); ++i) {
    const DiskSample& a = disks[i];
    Key k = key_of(a.p);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({k.x + dx, k.y + dy, k.z + dz});
          if (it == grid.end()) continue;
          for (int j : it->second) {
            const DiskSample& b = disks[j];
            if (std::abs(a.fitting - b.fitting) < 2) continue;
            // Cross-sections this close along the route touch at any sharp turn (a tee's
            // branch, a mitre): a tube cannot run into itself within a quarter turn of its radii.
            if (std::abs(a.s - b.s) < 0.5 * M_PI * (a.r_outer + b.r_outer)) continue;
            if ((a.p - b.p).norm() >= a.r_outer + b.r_outer) continue;
            if (!DisksIntersect(a.p, a.n, a.r_outer - 1e-6, b.p, b.n, b.r_outer - 1e-6)) continue;
            const Fitting& fa = net_.fittings[std::max(a.fitting, b.fitting)];
            const Fitting& fb = net_.fittings[std::min(a.fitting, b.fitting)];
            throw InputError(net_.file, fa.loc, "route[" + std::to_string(fa.index) + "]",
                             "the route runs into itself: this " +
                                 std::string(ToString(fa.type())) + " overlaps route[" +
                                 std::to_string(fb.index) + "] (" +
                                 std::string(ToString(fb.type())) + ") near " +
                                 FmtVec(0.5 * (a.p + b.p)) + " mm (pipe axes " +
                                 FmtFixed((a.p - b.p).norm()) + " mm apart there, outside radii " +
                                 FmtFixed(a.r_outer) + " + " + FmtFixed(b.r_outer) + " mm)");
          }
        }
    grid[k].push_back(i);
  }
}

}  // namespace pipeclimb::network
