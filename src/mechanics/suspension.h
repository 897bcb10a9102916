// The suspension model (docs/model.md §6): each module a rigid bar parallel to the robot's axis on
// two spring linkages; the bar takes its least-energy position against the wall; the body offset
// balances the module forces and gravity. Units: mm, N, kg, degrees.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/units.h"
#include "mechanics/wall.h"
#include "robot/robot.h"

namespace pipeclimb::mechanics {

struct ModuleState {
  double c_front = 0;   ///< compression at the front linkage (x > 0), mm
  double c_rear = 0;    ///< at the rear linkage
  double tilt_deg = 0;  ///< |angle| of the bar to the robot's axis
  double normal_n = 0;  ///< k (c_front + c_rear): the module's push on the wall
  int contacts = 0;     ///< rollers touching the wall
  double gap_mm = 0;    ///< no contact: nearest roller's gap to the wall (inf over an opening)
  int rollers = 0;
  std::array<double, 16> wall_mm{};   ///< wall distance from the axis at each roller
  std::array<double, 16> roller_c{};  ///< compression at each roller (bar position)
  double MaxCompression() const { return std::max(c_front, c_rear); }
};

/// The two-variable QP: minimise c_f^2 + c_r^2 subject to the bar not passing through the wall
/// at any roller (c(x_k) >= rho_free - d_k) and the extension stops (c >= 0). The compression
/// stop and the tilt limit are not imposed: the verdicts compare the result with them.
/// `wall_mm[k]` is the wall distance at roller k (+inf: no wall).
ModuleState SolveModule(const robot::Robot& robot, std::span<const double> wall_mm);

struct PoseState {
  double s = 0;                       ///< body centre on the route
  int fitting = 0;                    ///< fitting at the body centre
  double delta_e1 = 0, delta_e2 = 0;  ///< body offset in the frame, mm
  std::array<ModuleState, 3> modules;
  double chassis_clearance_mm = 0;  ///< nearest chassis corner to the wall
  double climb = 0;                 ///< t . z: 1 climbing vertically, -1 descending
  bool balanced = true;             ///< the body offset balances forces and gravity
};

class PoseSolver {
 public:
  PoseSolver(const network::Route& route, const robot::Robot& robot, const WallModel& wall);
  /// The pose of the body centre at s, roll mu (degrees), from a guess of the body offset.
  PoseState Solve(double s, double mu_deg, double guess_e1 = 0, double guess_e2 = 0) const;
  /// The module states for a given body offset (no balance).
  std::array<ModuleState, 3> ModulesAt(const network::Pose& pose, double mu_deg, double d1,
                                       double d2) const;

 private:
  std::array<ModuleState, 3> ModulesAlong(const network::Pose& pose, const std::array<Vec3, 3>& u,
                                          double d1, double d2) const;
  const network::Route& route_;
  const robot::Robot& robot_;
  const WallModel& wall_;
};

}  // namespace pipeclimb::mechanics
