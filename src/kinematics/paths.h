// Per-track path lengths and no-slip track speeds (docs/model.md §2-3), for any robot orientation.
//
// Track i's module points along u_i = cos(mu_i) e1 + sin(mu_i) e2 of the parallel-transported
// frame, mu_A = mu, mu_B = mu + 120°, mu_C = mu + 240°. Its contact point is p(s) + r_w(s) u_i(s)
// (the track surface touches the wall). Units: mm, s, degrees at the interface.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "network/route.h"
#include "robot/robot.h"

namespace pipeclimb::kinematics {

/// Module directions in world coordinates for roll angle mu (degrees) in frame f.
std::array<network::Vec3, 3> ModuleDirections(const network::Frame& f, double mu_deg);

struct TrackPath {
  double path_mm = 0;      ///< distance the track's contact point travels through the fitting
  double speed_ratio = 0;  ///< track speed / body speed = path / centreline
  double speed_mm_s = 0;   ///< speed_ratio x the body speed of the robot's 3-OOD drive
};

struct FittingPaths {
  int index = 0;
  double centerline_mm = 0;
  std::array<TrackPath, 3> tracks;
  std::array<double, 3> cos_theta = {0, 0, 0};  ///< arcs: u_i . n (1 = intrados)
  double t_enter_s = 0;  ///< when the body centre enters (clamped to the traverse)
  double t_leave_s = 0;
  bool corner = false;    ///< a tee into its branch: a corner no track can follow
  double Spread() const;  ///< largest minus smallest speed ratio
};

struct OrientationPaths {
  double mu_deg = 0;
  std::array<double, 3> total_path_mm = {0, 0, 0};
  std::vector<FittingPaths> fittings;
  int widest_fitting = 0;  ///< the fitting with the largest speed spread
  double widest_spread = 0;
};

struct Timeline {
  double body_speed_mm_s = 0;  ///< v_R = j omega_u / k x sprocket radius (P 8)
  double start_s_mm = 0;       ///< the body centre starts L_R/2 into the route
  double end_s_mm = 0;         ///< and stops L_R/2 before its end (before a cap's head)
  double traverse_time_s = 0;
};

/// Throws InputError (naming the network file) if the route is shorter than the robot.
Timeline MakeTimeline(const network::Route& route, const robot::Robot& robot);

/// Closed-form paths of the three tracks through every fitting for roll angle mu (degrees).
OrientationPaths ComputePaths(const network::Route& route, const robot::Robot& robot,
                              const Timeline& timeline, double mu_deg);

/// The orientations of `--mu all` (0..119 at 1°) or of a sweep step.
std::vector<double> SweepAngles(double step_deg);

}  // namespace pipeclimb::kinematics
