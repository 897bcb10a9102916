#include "mechanics/suspension.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <span>

#include "kinematics/paths.h"

namespace pipeclimb::mechanics {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Constraint {
  double a_f, a_r, b;  // a_f c_f + a_r c_r >= b
};
}  // namespace

ModuleState SolveModule(const robot::Robot& robot, std::span<const double> wall_mm) {
  const double xf = robot.linkage_offsets_mm[1], xr = robot.linkage_offsets_mm[0];
  const double span = xf - xr;
  const auto& rollers = robot.roller_offsets_mm;
  constexpr size_t kMax = 2 + 16;  // robot files allow at most 16 rollers
  std::array<Constraint, kMax> cons_store;
  std::array<double, 16> need;
  size_t nc = 0;
  cons_store[nc++] = {1, 0, 0};  // extension stops
  cons_store[nc++] = {0, 1, 0};
  for (size_t k = 0; k < rollers.size(); ++k) {
    need[k] = -kInf;
    if (!std::isfinite(wall_mm[k])) continue;
    need[k] = robot.free_radius_mm - wall_mm[k];
    double wf = (rollers[k] - xr) / span, wr = (xf - rollers[k]) / span;
    cons_store[nc++] = {wf, wr, need[k]};
  }
  const auto cons = std::span<const Constraint>(cons_store.data(), nc);
  auto feasible = [&](double cf, double cr) {
    for (const auto& c : cons)
      if (c.a_f * cf + c.a_r * cr < c.b - 1e-9) return false;
    return true;
  };
  // The least-norm point of a convex polygon: the origin, a projection onto an edge line, or a
  // vertex. Few constraints: enumerate.
  double best_f = 0, best_r = 0, best = kInf;
  auto consider = [&](double cf, double cr) {
    double e = cf * cf + cr * cr;
    if (e < best - 1e-15 && feasible(cf, cr)) {
      best = e;
      best_f = cf;
      best_r = cr;
    }
  };
  consider(0, 0);
  for (const auto& c : cons) {
    if (best == 0) break;  // fully extended: no wall within reach
    double n2 = c.a_f * c.a_f + c.a_r * c.a_r;
    consider(c.b * c.a_f / n2, c.b * c.a_r / n2);
  }
  for (size_t i = 0; i < cons.size(); ++i)
    for (size_t j = i + 1; j < cons.size(); ++j) {
      double det = cons[i].a_f * cons[j].a_r - cons[i].a_r * cons[j].a_f;
      if (std::abs(det) < 1e-12) continue;
      double cf = (cons[i].b * cons[j].a_r - cons[i].a_r * cons[j].b) / det;
      double cr = (cons[i].a_f * cons[j].b - cons[i].b * cons[j].a_f) / det;
      consider(cf, cr);
    }
  best_f = std::max(0.0, best_f);  // feasible to 1e-9: no "-0.000"
  best_r = std::max(0.0, best_r);
  ModuleState m;
  m.c_front = best_f;
  m.c_rear = best_r;
  m.tilt_deg = units::Deg(std::atan(std::abs(best_f - best_r) / span));
  m.normal_n = robot.spring_rate_n_per_mm * (best_f + best_r);
  m.rollers = static_cast<int>(rollers.size());
  m.gap_mm = kInf;
  for (size_t k = 0; k < rollers.size(); ++k) {
    double wf = (rollers[k] - xr) / span, wr = (xf - rollers[k]) / span;
    double c = wf * best_f + wr * best_r;
    m.wall_mm[k] = wall_mm[k];
    m.roller_c[k] = c;
    if (!std::isfinite(wall_mm[k])) continue;
    double gap = c - need[k];  // >= 0: how far the roller stands off the wall
    if (gap < 1e-6)
      ++m.contacts;
    else
      m.gap_mm = std::min(m.gap_mm, gap);
  }
  if (m.contacts > 0) m.gap_mm = 0;
  return m;
}

PoseSolver::PoseSolver(const network::Route& route, const robot::Robot& robot,
                       const WallModel& wall)
    : route_(route), robot_(robot), wall_(wall) {}

std::array<ModuleState, 3> PoseSolver::ModulesAt(const network::Pose& pose, double mu_deg,
                                                 double d1, double d2) const {
  return ModulesAlong(pose, kinematics::ModuleDirections(pose.f, mu_deg), d1, d2);
}

std::array<ModuleState, 3> PoseSolver::ModulesAlong(const network::Pose& pose,
                                                    const std::array<Vec3, 3>& u, double d1,
                                                    double d2) const {
  const Vec3 axis = pose.p + d1 * pose.f.e1 + d2 * pose.f.e2;
  std::array<ModuleState, 3> out;
  std::array<double, 16> wall_store;
  const std::span<double> wall(wall_store.data(), robot_.roller_offsets_mm.size());
  for (int i = 0; i < 3; ++i) {
    for (size_t k = 0; k < wall.size(); ++k) {
      const double x = robot_.roller_offsets_mm[k];
      wall[k] = wall_.Ray(axis + x * pose.f.t, u[i], pose.s + x);
    }
    out[i] = SolveModule(robot_, wall);
  }
  return out;
}

PoseState PoseSolver::Solve(double s, double mu_deg, double guess_e1, double guess_e2) const {
  PoseState st;
  network::Pose pose = route_.At(s);
  st.s = pose.s;
  st.fitting = pose.fitting;
  st.climb = pose.f.t.z();
  const auto u_W = kinematics::ModuleDirections(pose.f, mu_deg);
  Eigen::Vector2d u_F[3];
  for (int i = 0; i < 3; ++i) u_F[i] = {u_W[i].dot(pose.f.e1), u_W[i].dot(pose.f.e2)};
  // Gravity across the pipe, in the frame: the springs must carry m g_perp.
  const Vec3 g_W(0, 0, -units::kGravity);
  const Vec3 g_perp_W = g_W - g_W.dot(pose.f.t) * pose.f.t;
  const Eigen::Vector2d weight_F =
      robot_.mass_kg * Eigen::Vector2d(g_perp_W.dot(pose.f.e1), g_perp_W.dot(pose.f.e2));
  const double K = 2 * robot_.spring_rate_n_per_mm;  // one module, both linkages
  Eigen::Vector2d delta_F(guess_e1, guess_e2);
  std::array<ModuleState, 3> mods;
  auto residual = [&](const Eigen::Vector2d& dd, std::array<ModuleState, 3>& m) {
    m = ModulesAlong(pose, u_W, dd.x(), dd.y());
    Eigen::Vector2d f = -weight_F;
    for (int i = 0; i < 3; ++i) f += m[i].normal_n * u_F[i];
    return f;  // sum N_i u_i - m g_perp: zero at balance
  };
  Eigen::Vector2d f = residual(delta_F, mods);
  const double tol = 1e-5 * (1 + robot_.mass_kg * units::kGravity);  // N
  st.balanced = f.norm() < tol;
  // Chord Newton with the stiffness of the modules in contact: d(sum N u)/d(delta) = sum K u u^T.
  for (int it = 0; it < 60 && !st.balanced; ++it) {
    Eigen::Matrix2d J = 1e-3 * K * Eigen::Matrix2d::Identity();
    int touching = 0;
    for (int i = 0; i < 3; ++i)
      if (mods[i].contacts > 0) {
        J += K * u_F[i] * u_F[i].transpose();
        ++touching;
      }
    if (touching == 0) break;  // nothing touches the wall: nothing can hold the body
    Eigen::Vector2d step = -J.ldlt().solve(f);
    if (step.norm() > 5) step *= 5 / step.norm();
    // Backtrack until the residual falls.
    double t = 1;
    std::array<ModuleState, 3> trial;
    Eigen::Vector2d fn;
    for (int b = 0; b < 8; ++b) {
      fn = residual(delta_F + t * step, trial);
      if (fn.norm() < f.norm()) break;
      t *= 0.5;
    }
    delta_F += t * step;
    mods = trial;
    f = fn;
    st.balanced = f.norm() < tol;
    if (delta_F.norm() > robot_.free_radius_mm) break;  // no equilibrium: nothing holds the body
  }
  if (!st.balanced) {
    // No equilibrium (a module over an opening, a bore out of reach): report the modules at the
    // guessed offset rather than wherever the iteration wandered.
    delta_F = Eigen::Vector2d(guess_e1, guess_e2);
    mods = ModulesAlong(pose, u_W, delta_F.x(), delta_F.y());
  }
  st.delta_e1 = delta_F.x();
  st.delta_e2 = delta_F.y();
  st.modules = mods;
  // Chassis: nonagon corners between the modules, at both ends and the middle.
  const Vec3 p_axis_W = pose.p + delta_F.x() * pose.f.e1 + delta_F.y() * pose.f.e2;
  double clear = std::numeric_limits<double>::infinity();
  const int sides = robot_.chassis_sides;
  std::vector<Vec3> corner_W(sides);
  for (int j = 0; j < sides; ++j) {
    double a = units::Rad(mu_deg + 60.0 + 360.0 * j / sides);
    corner_W[j] =
        robot_.chassis_circumradius_mm * (std::cos(a) * pose.f.e1 + std::sin(a) * pose.f.e2);
  }
  for (double x : {-0.5 * robot_.chassis_length_mm, 0.0, 0.5 * robot_.chassis_length_mm})
    for (int j = 0; j < sides; ++j)
      clear = std::min(clear, wall_.Clearance(p_axis_W + x * pose.f.t + corner_W[j], pose.s + x));
  st.chassis_clearance_mm = clear;
  return st;
}

}  // namespace pipeclimb::mechanics
