// The route: the network's centreline as straight lines and circular arcs, with frames
// parallel-transported along it (docs/model.md §1-2). Units: millimetres, radians inside.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "network/network.h"

namespace pipeclimb::network {

/// An orthonormal frame on the centreline: t along the route, e1 the robot's roll reference
/// (module A at mu = 0 points along e1), e2 = t x e1. Parallel-transported: it never rolls.
struct Frame {
  Vec3 t = Vec3::UnitZ();
  Vec3 e1 = Vec3::UnitX();
  Vec3 e2 = Vec3::UnitY();
};

/// One piece of centreline. Lines run along `dir`, which is f0.t except in an eccentric reducer:
/// there the circle centres move along a line inclined to the pipe axis while the frame (and so
/// the robot's axis and its cross-sections) stays parallel to the pipe axis. Arcs turn about
/// `binormal` through `angle_rad`.
struct Segment {
  enum class Kind { kLine, kArc };
  Kind kind = Kind::kLine;
  int fitting = 0;
  double s0 = 0;      ///< arc length at its start
  double length = 0;  ///< > 0
  Vec3 p0 = Vec3::Zero();
  Frame f0;                  ///< frame at its start
  Vec3 dir = Vec3::UnitZ();  ///< lines: unit direction of the centre line
  double r0 = 0, r1 = 0;     ///< bore radius at start and end (linear in between)
  // arcs
  Vec3 center = Vec3::Zero();
  double radius = 0;
  Vec3 normal0 = Vec3::Zero();  ///< inward normal (towards the centre) at the start
  Vec3 binormal = Vec3::Zero();
  double angle_rad = 0;
};

/// A cross-section between two fittings (or at the route's ends): the pipe axis there.
struct Joint {
  double s = 0;
  Vec3 p = Vec3::Zero();
  Frame f;  ///< f.t is the pipe axis (the joint's plane normal)
  double bore_radius = 0;
};

/// The geometry of one fitting on the route.
struct FittingGeom {
  int index = 0;
  int first_segment = 0, segment_count = 0;
  double s0 = 0, s1 = 0;  ///< arc length where it starts and ends
  // tees: the branch (follow run) or the dead run end (follow branch)
  Vec3 tee_center = Vec3::Zero();
  Vec3 branch_dir = Vec3::Zero();  ///< unit, perpendicular to the run
  Vec3 run_dir = Vec3::Zero();
};

/// Everything known at one arc length.
struct Pose {
  double s = 0;
  Vec3 p = Vec3::Zero();
  Frame f;
  double curvature = 0;        ///< 1/R in arcs, 0 in lines (1/mm)
  Vec3 normal = Vec3::Zero();  ///< inward normal in arcs, zero in lines
  double bore_radius = 0;
  int fitting = 0;
  int segment = 0;
};

class Route {
 public:
  /// Builds the centreline. Throws InputError for a `toward` parallel to the route, a route
  /// whose pipe runs into itself (naming both fittings), and other geometric impossibilities.
  explicit Route(Network net);

  const Network& network() const { return net_; }
  double length() const { return length_; }
  const std::vector<Segment>& segments() const { return segments_; }
  const std::vector<FittingGeom>& fittings() const { return fittings_; }
  /// joints()[i] is the inlet of fitting i; joints()[i + 1] its outlet.
  const std::vector<Joint>& joints() const { return joints_; }
  /// How mu = 0 was defined: "inward normal of the first bend (route[1])", "start.up", ...
  const std::string& mu_reference() const { return mu_reference_; }

  /// Pose at arc length s, clamped to [0, length()].
  Pose At(double s) const;
  /// Index of the segment containing s (the later one at a boundary).
  int SegmentAt(double s) const;

  /// Axis-aligned bounds of the bore surface (min, max).
  std::pair<Vec3, Vec3> Bounds() const;

 private:
  void Build();
  void CheckSelfIntersection() const;

  Network net_;
  std::vector<Segment> segments_;
  std::vector<FittingGeom> fittings_;
  std::vector<Joint> joints_;
  double length_ = 0;
  std::string mu_reference_;
};

/// Pose along one segment at local arc length u in [0, length].
Pose SegmentPose(const Segment& seg, double u);

}  // namespace pipeclimb::network
