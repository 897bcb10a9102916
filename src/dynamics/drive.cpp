#include "dynamics/drive.h"

#include <stdexcept>

#include "core/errors.h"
#include "core/units.h"

namespace pipeclimb::dynamics {

std::string_view ToString(Layout l) {
  switch (l) {
    case Layout::k3ood:
      return "3ood";
    case Layout::kCascade:
      return "cascade";
    case Layout::kLocked:
      return "locked";
    case Layout::kScheduled:
      return "scheduled";
  }
  return "?";
}

Layout ParseLayout(const std::string& name) {
  if (name == "3ood") return Layout::k3ood;
  if (name == "cascade") return Layout::kCascade;
  if (name == "locked") return Layout::kLocked;
  if (name == "scheduled") return Layout::kScheduled;
  throw InputError("command line", {}, "--drive",
                   "\"" + name + "\" is not a drive (allowed: 3ood, cascade, locked, scheduled)");
}

Eigen::Vector3d DriveMap::Particular() const {
  return C.completeOrthogonalDecomposition().solve(b);
}

DriveMap MakeDrive(Layout layout, const robot::Robot& robot, int z,
                   const Eigen::Vector3d& scheduled) {
  const double wu = units::RadPerS(robot.input_rpm);
  const double k = robot.reduction_k, j = robot.output_ratio_j;
  DriveMap d;
  d.layout = layout;
  switch (layout) {
    case Layout::k3ood:  // (k / 3j)(w1 + w2 + w3) = w_u  (P 1-4)
      d.C = Eigen::RowVector3d::Constant(k / (3 * j));
      d.b = Eigen::VectorXd::Constant(1, wu);
      break;
    case Layout::kCascade: {  // w_Z / 2 + w_X / 4 + w_Y / 4 = w_u / k', k' = k / j
      Eigen::RowVector3d row = Eigen::RowVector3d::Constant(0.25);
      row[z] = 0.5;
      d.C = (k / j) * row;
      d.b = Eigen::VectorXd::Constant(1, wu);
      break;
    }
    case Layout::kLocked:
      d.C = Eigen::Matrix3d::Identity();
      d.b = Eigen::Vector3d::Constant(j * wu / k);
      break;
    case Layout::kScheduled:
      d.C = Eigen::Matrix3d::Identity();
      d.b = scheduled;
      break;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(d.C);
  d.free = lu.kernel();
  if (d.free.cols() == 1 && d.free.norm() < 1e-14) d.free.resize(3, 0);  // full rank: no freedom
  return d;
}

SideGearModel::SideGearModel(const robot::Robot& robot)
    : k(robot.reduction_k), j(robot.output_ratio_j) {
  ring.setZero();
  ring(0, 0) = ring(0, 1) = 1;  // w1 + w2
  ring(1, 2) = ring(1, 3) = 1;  // w3 + w4
  ring(2, 4) = ring(2, 5) = 1;  // w5 + w6
  outputs.setZero();
  outputs(0, 0) = outputs(0, 2) = j / 2;  // O1 = j (w1 + w3) / 2
  outputs(1, 3) = outputs(1, 5) = j / 2;  // O2 = j (w4 + w6) / 2
  outputs(2, 1) = outputs(2, 4) = j / 2;  // O3 = j (w2 + w5) / 2
}

Eigen::Matrix<double, 6, 1> SideGearModel::SideGears(const Eigen::Vector3d& omega_out,
                                                     double omega_u) const {
  // [ring; outputs] w = [2 w_u / k (x3); omega_out]: six equations of rank five (the outputs'
  // sum is fixed by the rings), solved in least norm, then checked.
  Eigen::Matrix<double, 6, 6> A;
  A << ring, outputs;
  Eigen::Matrix<double, 6, 1> rhs;
  rhs << Eigen::Vector3d::Constant(2 * omega_u / k), omega_out;
  Eigen::Matrix<double, 6, 1> w = A.completeOrthogonalDecomposition().solve(rhs);
  PC_DEMAND((A * w - rhs).norm() <= 1e-9 * (1 + rhs.norm()),
            "output speeds that sum to 3 j omega_u / k");
  return w;
}

Eigen::Vector3d SideGearModel::StaticTorques(double tau_u) const {
  // Each ring gear takes k tau_u / 3 and splits it equally between its two side gears (an open
  // differential); each output collects its two side gears' torques through j: by virtual work
  // tau_side = outputs^T tau_out, so tau_out solves outputs^T tau_out = tau_side.
  Eigen::Matrix<double, 6, 1> side = Eigen::Matrix<double, 6, 1>::Constant(k * tau_u / 6);
  return outputs.transpose().completeOrthogonalDecomposition().solve(side);
}

}  // namespace pipeclimb::dynamics
