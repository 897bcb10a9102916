// Mirror symmetry of a route (traverse.h MirrorSum): a roll and its mirror image traverse alike,
// so one is solved and the other reflected from it.
#include <cmath>
#include <optional>

#include "verdicts/traverse.h"

namespace pipeclimb::verdicts {

using mechanics::BodyDof;
using mechanics::PoseSolver;
using mechanics::PoseState;
using network::FittingType;
using network::Segment;
using network::Vec3;

std::optional<double> MirrorSum(const network::Route& route, const robot::Robot& robot,
                                const mechanics::WallModel& wall) {
  // The wall on the mesh is not exactly symmetric (its triangles), nor a chassis whose corners
  // do not repeat every 120°.
  if (wall.UsesMesh() || robot.chassis_sides % 3 != 0) return std::nullopt;
  // Directions that must lie in the mirror plane.
  std::vector<Vec3> in_plane = {Vec3::UnitZ()};
  for (const Segment& sg : route.segments()) {
    in_plane.push_back(sg.f0.t);
    if (sg.kind == Segment::Kind::kArc) in_plane.push_back(sg.normal0);
    if (sg.kind == Segment::Kind::kLine) in_plane.push_back(sg.dir);  // an eccentric reducer's
  }
  for (const auto& f : route.network().fittings)
    if (f.get<network::Tee>()) {
      if (f.IntoBranch()) return std::nullopt;
      in_plane.push_back(route.fittings()[f.index].branch_dir);
    }
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const Vec3& v : in_plane) S += v * v.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S);
  const double tol = 1e-18 * static_cast<double>(in_plane.size());
  if (eig.eigenvalues()[0] > tol) return std::nullopt;  // no plane holds them all
  const network::Frame& f0 = route.segments().front().f0;
  Vec3 n = eig.eigenvectors().col(0);
  if (eig.eigenvalues()[1] <= tol) {  // one line (a vertical straight): the plane through e1
    n = f0.e2;
  }
  // The plane's normal in the route frame: its angle must be the same all along the route.
  const double n1 = n.dot(f0.e1), n2 = n.dot(f0.e2);
  for (const Segment& sg : route.segments())
    if (std::abs(n.dot(sg.f0.e1) - n1) > 1e-9 || std::abs(n.dot(sg.f0.e2) - n2) > 1e-9)
      return std::nullopt;
  // The plane holds t and p = n x t; p's angle from e1 is beta.
  const double beta = units::Deg(std::atan2(n1, -n2));  // p = (-n2, n1) in (e1, e2)
  double sum = std::fmod(2 * beta, 360.0);
  if (sum < 0) sum += 360;
  if (sum > 360 - 1e-9) sum = 0;
  return sum;
}

double MirrorRoll(double mirror_sum_deg, double mu_deg) {
  double m = std::fmod(mirror_sum_deg - mu_deg, 120.0);
  if (m < 0) m += 120;
  if (m > 120 - 1e-9) m = 0;
  return m;
}

Traversal MirroredTraversal(const Traversal& t, double mirror_sum_deg,
                            const mechanics::PoseSolver& solver) {
  const network::Route& route = solver.route();
  const robot::Robot& robot = solver.robot();
  const double mu = MirrorRoll(mirror_sum_deg, t.mu_deg);
  // Reflection in the plane through t at angle beta from e1: a direction across the pipe at angle
  // theta goes to 2 beta - theta.
  const double two_beta = units::Rad(mirror_sum_deg);
  const double c2 = std::cos(two_beta), s2 = std::sin(two_beta);
  auto reflect = [&](double& x, double& y) {
    const double rx = c2 * x + s2 * y, ry = s2 * x - c2 * y;
    x = rx;
    y = ry;
  };
  // Module i (at mu + 120 i) goes to 2 beta - mu - 120 i = mu' + 120 j.
  const int m = static_cast<int>(std::lround((mu - (mirror_sum_deg - t.mu_deg)) / 120.0));
  auto module = [&](int i) { return i < 0 ? i : ((-i - m) % 3 + 3) % 3; };
  const double branch_s = BranchStop(route, robot);
  auto pose = [&](const PoseState& p) {
    BodyDof d = p.dof;
    reflect(d.delta_e1, d.delta_e2);
    reflect(d.tilt_e1, d.tilt_e2);
    PoseState q = solver.At(p.s, mu, d);
    q.balanced = p.balanced;  // a reflected equilibrium is one (its residuals: recomputed)
    return q;
  };
  Traversal r;
  r.mu_deg = mu;
  r.start_s = t.start_s;
  r.end_s = t.end_s;
  r.complete = t.complete;
  r.reach_s = t.reach_s;
  for (int c = 0; c < kCheckCount; ++c) {
    r.worst[c].margin = t.worst[c].margin;
    if (!t.worst[c].pose) continue;
    r.worst[c].pose = pose(*t.worst[c].pose);
    r.worst[c].margins = Margins(route, robot, *r.worst[c].pose, branch_s);
    ++r.poses;
  }
  if (t.failure_pose) {
    r.failure_pose = pose(*t.failure_pose);
    r.failure_margins = Margins(route, robot, *r.failure_pose, branch_s);
    r.failure = t.failure;
    ++r.poses;
  }
  for (const ContactEvent& e : t.events) r.events.push_back({e.s_mm, module(e.module), e.what});
  return r;
}

}  // namespace pipeclimb::verdicts
