// The suspension model (docs/model.md §6): equilibrium poses. Each module is a rigid bar on two
// spring linkages with extension stops, free to slide along its stroke direction u_i (across the
// body's axis) and to tilt in the plane of u_i and the axis; its rollers touch the wall
// unilaterally. At a body position the rigid body (its offset across the pipe and the tilt of its
// axis: four unknowns) and every bar are in force and moment balance under gravity, the springs,
// the wall contacts at the rollers and the stop reactions, which are internal (they do not reach
// the wall). A roller's wall force acts along -u_i with the bar's contact multiplier as its size;
// the wall's tangential reaction (along the axis: traction and the bore's slope; across it:
// friction) is the tracks' and is not part of the pose problem. The axial force and the roll
// moment are the drive's (docs/model.md §5).
//
// Frames: _W world; the route frame (t, e1, e2) at the body centre's arc length; the body frame
// (a, e1', e2') is the route frame turned by the body's tilt. Units: mm, N, N mm, kg, degrees at
// the interface (radians inside).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/units.h"
#include "mechanics/wall.h"
#include "robot/robot.h"

namespace pipeclimb::mechanics {

inline constexpr int kMaxRollers = 16;

struct ModuleState {
  double c_front = 0;  ///< compression at the front linkage (x > 0), mm
  double c_rear = 0;   ///< at the rear linkage
  /// Extension-stop reactions at the front and rear linkages (>= 0, N): they pull the bar back
  /// towards the body and are internal to the module; none when the linkage is off its stop.
  double stop_front_n = 0, stop_rear_n = 0;
  double tilt_deg = 0;  ///< |angle| of the bar to the robot's axis
  /// The wall's push on the module: the sum of the roller contact forces, = k (c_f + c_r) minus
  /// the stop reactions.
  double normal_n = 0;
  int contacts = 0;       ///< rollers touching the wall
  uint32_t touching = 0;  ///< bit k: roller k touches the wall
  double gap_mm = 0;      ///< no contact: nearest roller's gap to the wall (inf over an opening)
  int rollers = 0;
  std::array<double, kMaxRollers> wall_mm{};   ///< wall distance from the body axis at each roller
  std::array<double, kMaxRollers> roller_c{};  ///< compression at each roller (bar position)
  std::array<double, kMaxRollers> roller_n{};  ///< wall force at each roller, along -u, N
  /// Rim contacts: where the wall under the bar ends at an opening's edge (between a roller on
  /// the wall and one over the opening), the bar's own edge rests on the rim.
  static constexpr int kMaxRims = 4;
  int rims = 0;
  int rim_contacts = 0;
  std::array<double, kMaxRims> rim_x{};        ///< along the body axis from its centre, mm
  std::array<double, kMaxRims> rim_wall_mm{};  ///< wall distance at the rim (its wall side)
  std::array<double, kMaxRims> rim_n{};        ///< wall force on the bar there, along -u, N
  int Supports() const { return contacts + rim_contacts; }
  double MaxCompression() const { return std::max(c_front, c_rear); }
  /// The linkage's push on the body, k c - stop reaction, at the front / rear linkage (N).
  double LinkFront(double k) const { return k * c_front - stop_front_n; }
  double LinkRear(double k) const { return k * c_rear - stop_rear_n; }
};

/// One bar against the wall: minimise the spring energy k/2 (c_f^2 + c_r^2) subject to no roller
/// passing through the wall (c(x_k) >= rho_free - d_k) and the extension stops (c >= 0); solved
/// exactly by enumerating the candidate points of the two-variable problem. Its KKT multipliers
/// are the roller contact forces and the stop reactions (the least-norm ones where three rollers
/// on one line make them indeterminate). The compression stop and the tilt limit are not imposed:
/// the verdicts compare the result with them. `wall_mm[k]` is the wall distance at roller k (+inf:
/// no wall).
/// `rims`: extra points of the bar at axial offsets x (from the body centre) with their wall
/// distances, where the bar's edge meets an opening's rim.
struct RimProbe {
  double x_mm = 0, wall_mm = 0;
};
ModuleState SolveModule(const robot::Robot& robot, std::span<const double> wall_mm,
                        std::span<const RimProbe> rims = {});

/// The compression of a module's bar at axial offset x from the body centre (mm): the bar is
/// straight, so linear through its rear and front linkages' compressions (beyond them, extended).
double BarCompression(const robot::Robot& robot, const ModuleState& m, double x_mm);

/// Where the body is: its offset across the pipe in the route frame (e1, e2) and the tilt of its
/// axis towards e1 and e2 (radians).
struct BodyDof {
  double delta_e1 = 0, delta_e2 = 0;
  double tilt_e1 = 0, tilt_e2 = 0;
};

struct PoseState {
  double s = 0;     ///< body centre on the route (arc length of its cross-section)
  int fitting = 0;  ///< fitting at the body centre
  BodyDof dof;
  double delta_e1 = 0, delta_e2 = 0;        ///< = dof.delta_*, mm (kept for the records)
  double tilt_e1_deg = 0, tilt_e2_deg = 0;  ///< the body axis's tilt towards e1, e2
  Vec3 center_W = Vec3::Zero();             ///< body centre
  network::Frame body_W;                    ///< body frame: t = the body's axis a, e1', e2'
  std::array<Vec3, 3> u_W{};                ///< module directions, across the body axis
  std::array<ModuleState, 3> modules;
  double chassis_clearance_mm = 0;  ///< nearest chassis corner to the wall
  double climb = 0;                 ///< a . z: 1 climbing vertically, -1 descending
  /// An equilibrium was found: every force and moment residual below is under kForceTolN and
  /// kMomentTolNmm. False: nothing holds the body there (it falls); the modules are then those
  /// at the last body position tried.
  bool balanced = true;
  /// The largest residual force across the body axis (N) and moment about axes across it
  /// (N mm), of the wall contacts and gravity at this pose.
  double force_residual_n = 0, moment_residual_nmm = 0;
  double TiltDeg() const { return std::hypot(tilt_e1_deg, tilt_e2_deg); }
};

/// Residual tolerances of a balanced pose.
inline constexpr double kForceTolN = 1e-7, kMomentTolNmm = 1e-6;

/// The last Jacobian of the body balance along a traverse, reused while Newton converges with it.
struct SolverWarm {
  Eigen::Matrix4d jacobian = Eigen::Matrix4d::Zero();
  bool valid = false;
};

class PoseSolver {
 public:
  PoseSolver(const network::Route& route, const robot::Robot& robot, const WallModel& wall);
  /// The equilibrium pose of the body centre at s, roll mu (degrees), from a guess (the previous
  /// pose along the route: the pose the robot arrives in).
  /// `wide`: when Newton fails from the guess, try starts spread around it before concluding that
  /// nothing holds the body. A traverse follows its equilibrium by continuation instead (the
  /// robot is where its last pose was): where that ends the body is not held.
  PoseState Solve(double s, double mu_deg, const BodyDof& guess = {}, SolverWarm* warm = nullptr,
                  bool wide = true) const;
  /// The modules and the residuals at a given body position (no balance sought).
  PoseState At(double s, double mu_deg, const BodyDof& dof) const;

  const network::Route& route() const { return route_; }
  const robot::Robot& robot() const { return robot_; }
  const WallModel& wall() const { return wall_; }
  /// Balance evaluations so far (every body position tried, by every thread): the work measure
  /// the benchmarks report beside the time.
  long Evaluations() const { return evaluations_.load(std::memory_order_relaxed); }

 private:
  struct Eval;
  struct Roll;  // per solve: the module angles' cosines and sines, each roller's fitting
  /// `lifted`: per module, rollers taken off the wall (bit k: roller k cannot touch), or none.
  Eval Evaluate(const network::Pose& pose, const Roll& roll, const BodyDof& dof,
                const std::array<uint32_t, 3>* lifted = nullptr) const;
  PoseState Finish(const network::Pose& pose, double mu_deg, const Eval& e, bool balanced) const;
  const network::Route& route_;
  const robot::Robot& robot_;
  const WallModel& wall_;
  mutable std::atomic<long> evaluations_{0};
};

}  // namespace pipeclimb::mechanics
