// Drive layouts as linear maps (docs/model.md §4): output speeds omega (rad/s, one per track A, B,
// C) satisfy C omega = b. One solver serves them all.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>

#include "robot/robot.h"

namespace pipeclimb::dynamics {

enum class Layout { k3ood, kCascade, kLocked, kScheduled };
std::string_view ToString(Layout l);
/// "3ood", "cascade", "locked", "scheduled"; throws InputError otherwise.
Layout ParseLayout(const std::string& name);

/// The constraint rows C (m x 3) and right-hand side b (m) of a layout for input speed omega_u
/// (rad/s). `scheduled` gives b = the scheduled speeds (the caller supplies them per pose).
struct DriveMap {
  Layout layout = Layout::k3ood;
  Eigen::MatrixXd C;
  Eigen::VectorXd b;
  /// Basis of the free output motions (3 x (3 - m)): columns span the null space of C.
  Eigen::MatrixXd free;
  /// A particular solution of C omega = b.
  Eigen::Vector3d Particular() const;
};

/// `cascade_z` is the track on the first 2-output differential's own output (0 = A).
/// For `scheduled`, `scheduled_omega` are the three prescribed output speeds.
DriveMap MakeDrive(Layout layout, const robot::Robot& robot, int cascade_z = 0,
                   const Eigen::Vector3d& scheduled_omega = Eigen::Vector3d::Zero());

/// The 3-OOD at side-gear level (P 1-4): six side gears w1..w6 of the three 2-ODs, paired by
/// the three 2-IDs as (S1,S3) -> O1, (S4,S6) -> O2, (S2,S5) -> O3.
struct SideGearModel {
  /// Ring-gear constraints: rows of w1 + w2 = w3 + w4 = w5 + w6 = 2 omega_u / k (3 x 6).
  Eigen::Matrix<double, 3, 6> ring;
  /// Outputs from side gears: O = G w, each output j x the mean of its two side gears (3 x 6).
  Eigen::Matrix<double, 3, 6> outputs;
  explicit SideGearModel(const robot::Robot& robot);
  /// Side-gear speeds for given output speeds that satisfy the ring constraints (least norm in
  /// the internal mode); throws if the outputs violate their sum.
  Eigen::Matrix<double, 6, 1> SideGears(const Eigen::Vector3d& omega_out, double omega_u) const;
  /// Static output torques for input torque tau_u with no inertia, by virtual work.
  Eigen::Vector3d StaticTorques(double tau_u) const;
  double k, j;
};

}  // namespace pipeclimb::dynamics
