#include "mechanics/suspension.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <span>

#include "core/errors.h"
#include "core/units.h"

namespace pipeclimb::mechanics {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Evaluations on this thread: counted here and added to the solver's shared total once per
// solve (an atomic add per evaluation made the two threads of a check contend for one cache line).
thread_local long tl_evaluations = 0;

// Adds this thread's evaluations since construction to `total` when it goes out of scope.
class CountEvaluations {
 public:
  explicit CountEvaluations(std::atomic<long>& total) : total_(total), start_(tl_evaluations) {}
  ~CountEvaluations() { total_.fetch_add(tl_evaluations - start_, std::memory_order_relaxed); }
  CountEvaluations(const CountEvaluations&) = delete;
  CountEvaluations& operator=(const CountEvaluations&) = delete;

 private:
  std::atomic<long>& total_;
  long start_;
};

struct Constraint {
  double a_f, a_r, b;  // a_f c_f + a_r c_r >= b
};

// The least-norm nonnegative multipliers with sum_j lambda_j a_j = g over the active
// constraints (the distribution of equally stiff contacts: least complementary energy). Dual:
// lambda = max(0, A y) where y minimises 1/2 |max(0, A y)|^2 - g.y, a convex piecewise quadratic
// in two variables: Newton with its exact Hessian on the positive set, a few steps.
void LeastNormMultipliers(std::span<const Constraint> act, const Eigen::Vector2d& g,
                          std::span<double> lambda) {
  const size_t n = act.size();
  for (size_t j = 0; j < n; ++j) lambda[j] = 0;
  if (n == 0 || g.squaredNorm() == 0) return;
  auto a = [&](size_t j) { return Eigen::Vector2d(act[j].a_f, act[j].a_r); };
  // One active constraint, or two independent ones: the multipliers are unique (the same the
  // least-norm problem gives), solved directly; kept when nonnegative.
  if (n == 1) {
    lambda[0] = std::max(0.0, a(0).dot(g) / a(0).squaredNorm());
    return;
  }
  if (n == 2) {
    Eigen::Matrix2d A;
    A << a(0), a(1);
    const double det = A.determinant();
    if (std::abs(det) > 1e-9 * A.squaredNorm()) {
      const Eigen::Vector2d l = A.inverse() * g;
      if (l[0] >= 0 && l[1] >= 0) {
        lambda[0] = l[0];
        lambda[1] = l[1];
        return;
      }
    }
  }
  auto solve = [&](const Eigen::Matrix2d& H, const Eigen::Vector2d& rhs) {
    const double det = H.determinant(), scale = H.squaredNorm();
    if (std::abs(det) > 1e-12 * scale) return Eigen::Vector2d(H.inverse() * rhs);
    // Rank one (all active normals parallel): the pseudo-inverse.
    const double tr = H.trace();
    return Eigen::Vector2d(tr > 0 ? Eigen::Vector2d(H * rhs / (tr * tr)) : Eigen::Vector2d::Zero());
  };
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  for (size_t j = 0; j < n; ++j) H += a(j) * a(j).transpose();
  Eigen::Vector2d y = solve(H, g);
  auto phi = [&](const Eigen::Vector2d& v) {
    double s = 0;
    for (size_t j = 0; j < n; ++j) {
      const double z = std::max(0.0, a(j).dot(v));
      s += 0.5 * z * z;
    }
    return s - g.dot(v);
  };
  for (int it = 0; it < 30; ++it) {
    Eigen::Vector2d grad = -g;
    Eigen::Matrix2d Hp = Eigen::Matrix2d::Zero();
    for (size_t j = 0; j < n; ++j) {
      const double z = a(j).dot(y);
      if (z > 0) {
        grad += z * a(j);
        Hp += a(j) * a(j).transpose();
      }
    }
    if (grad.norm() <= 1e-13 * (1 + g.norm())) break;
    if (Hp.squaredNorm() == 0) Hp = H;
    const Eigen::Vector2d step = -solve(Hp, grad);
    double t = 1;
    const double f0 = phi(y);
    while (t > 1e-8 && phi(y + t * step) > f0 - 1e-4 * t * std::abs(grad.dot(step))) t *= 0.5;
    y += t * step;
  }
  for (size_t j = 0; j < n; ++j) lambda[j] = std::max(0.0, a(j).dot(y));
}
}  // namespace

double BarCompression(const robot::Robot& robot, const ModuleState& m, double x_mm) {
  const double xr = robot.linkage_offsets_mm[0], xf = robot.linkage_offsets_mm[1];
  return m.c_rear + (m.c_front - m.c_rear) * (x_mm - xr) / (xf - xr);
}

ModuleState SolveModule(const robot::Robot& robot, std::span<const double> wall_mm,
                        std::span<const RimProbe> rims) {
  const double xf = robot.linkage_offsets_mm[1], xr = robot.linkage_offsets_mm[0];
  const double span = xf - xr;
  const auto& rollers = robot.roller_offsets_mm;
  PC_DEMAND(rollers.size() <= static_cast<size_t>(kMaxRollers), "at most 16 rollers");
  PC_DEMAND(rims.size() <= static_cast<size_t>(ModuleState::kMaxRims), "at most 4 rim probes");
  constexpr size_t kMax = 2 + kMaxRollers + ModuleState::kMaxRims;
  std::array<Constraint, kMax> cons_store;
  std::array<int, kMax> roller_of;  // constraint -> roller (-1, -2: front, rear stop)
  std::array<double, kMaxRollers> need;
  size_t nc = 0;
  cons_store[nc] = {1, 0, 0};  // extension stops
  roller_of[nc++] = -1;
  cons_store[nc] = {0, 1, 0};
  roller_of[nc++] = -2;
  for (size_t k = 0; k < rollers.size(); ++k) {
    need[k] = -kInf;
    if (!std::isfinite(wall_mm[k])) continue;
    need[k] = robot.free_radius_mm - wall_mm[k];
    double wf = (rollers[k] - xr) / span, wr = (xf - rollers[k]) / span;
    cons_store[nc] = {wf, wr, need[k]};
    roller_of[nc++] = static_cast<int>(k);
  }
  for (size_t j = 0; j < rims.size(); ++j) {  // rim probes: constraints 100 + j
    const double x = rims[j].x_mm;
    cons_store[nc] = {(x - xr) / span, (xf - x) / span, robot.free_radius_mm - rims[j].wall_mm};
    roller_of[nc++] = 100 + static_cast<int>(j);
  }
  const auto cons = std::span<const Constraint>(cons_store.data(), nc);
  auto feasible = [&](double cf, double cr) {
    for (const auto& c : cons)
      if (c.a_f * cf + c.a_r * cr < c.b - 1e-9) return false;
    return true;
  };
  // The least-norm point of a convex polygon: the origin, a projection onto an edge line, or a
  // vertex. Few constraints: enumerate. A feasible projection onto one constraint's line is the
  // least-norm point of that constraint's half-plane, which holds the polygon: it is the
  // optimum, and no vertex need be tried.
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
    if (best == 0) break;    // fully extended: no wall within reach
    if (c.b <= 0) continue;  // its line's nearest point is the origin or beyond it: infeasible
    double n2 = c.a_f * c.a_f + c.a_r * c.a_r;
    consider(c.b * c.a_f / n2, c.b * c.a_r / n2);
  }
  const bool projected = std::isfinite(best);
  for (size_t i = 0; i < cons.size() && best > 0 && !projected; ++i)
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
  m.rollers = static_cast<int>(rollers.size());
  m.gap_mm = kInf;
  // KKT: k c = sum_j lambda_j a_j over the active constraints (rollers on the wall, linkages on
  // their extension stops), lambda >= 0.
  const double k = robot.spring_rate_n_per_mm;
  std::array<Constraint, kMax> act_store;
  std::array<int, kMax> act_of;
  size_t na = 0;
  for (size_t j = 0; j < nc; ++j) {
    const Constraint& c = cons[j];
    if (c.a_f * best_f + c.a_r * best_r - c.b <= 1e-9 * (1 + std::abs(c.b))) {
      act_store[na] = c;
      act_of[na++] = roller_of[j];
    }
  }
  std::array<double, kMax> lambda{};
  LeastNormMultipliers(std::span<const Constraint>(act_store.data(), na),
                       Eigen::Vector2d(k * best_f, k * best_r), lambda);
  for (size_t j = 0; j < na; ++j) {
    if (act_of[j] == -1)
      m.stop_front_n = lambda[j];
    else if (act_of[j] == -2)
      m.stop_rear_n = lambda[j];
    else if (act_of[j] >= 100)
      m.rim_n[act_of[j] - 100] = lambda[j];
    else
      m.roller_n[act_of[j]] = lambda[j];
  }
  m.rims = static_cast<int>(rims.size());
  for (size_t j = 0; j < rims.size(); ++j) {
    const double x = rims[j].x_mm;
    const double c = ((x - xr) * best_f + (xf - x) * best_r) / span;
    m.rim_x[j] = x;
    m.rim_wall_mm[j] = rims[j].wall_mm;
    m.normal_n += m.rim_n[j];
    if (c - (robot.free_radius_mm - rims[j].wall_mm) < 1e-6) ++m.rim_contacts;
  }
  for (size_t r = 0; r < rollers.size(); ++r) {
    double wf = (rollers[r] - xr) / span, wr = (xf - rollers[r]) / span;
    double c = wf * best_f + wr * best_r;
    m.wall_mm[r] = wall_mm[r];
    m.roller_c[r] = c;
    m.normal_n += m.roller_n[r];
    if (!std::isfinite(wall_mm[r])) continue;
    double gap = c - need[r];  // >= 0: how far the roller stands off the wall
    if (gap < 1e-6) {
      ++m.contacts;
      m.touching |= 1u << r;
    } else {
      m.gap_mm = std::min(m.gap_mm, gap);
    }
  }
  if (m.contacts > 0) m.gap_mm = 0;
  return m;
}

PoseSolver::PoseSolver(const network::Route& route, const robot::Robot& robot,
                       const WallModel& wall)
    : route_(route), robot_(robot), wall_(wall) {}

struct PoseSolver::Eval {
  network::Frame body;
  Vec3 center = Vec3::Zero();
  std::array<Vec3, 3> u{};
  std::array<ModuleState, 3> mods;
  Eigen::Vector4d r = Eigen::Vector4d::Zero();  // F.e1', F.e2' (N), M.e1', M.e2' (N mm)
};

namespace {
using Vec4 = Eigen::Vector4d;
// Unknowns scaled to mm: the tilts times a lever of 100 mm; residuals to N: moments over it.
constexpr double kLever = 100;
constexpr double kFamilyTol = 1e-6;
constexpr double kLoadedN = 1e-6;  // a contact force above Newton's noise
// The family's directions: those the balance resists less than a thousandth as much as its
// stiffest (a family seen from its end resists a little along the end's contact; balancing
// again decides, and a move that does not lessen the tilt is not taken).
constexpr double kSoftRatio = 1e-3;
Vec4 ToQ(const BodyDof& d) {
  return {d.delta_e1, d.delta_e2, kLever * d.tilt_e1, kLever * d.tilt_e2};
}
BodyDof ToDof(const Vec4& q) { return {q[0], q[1], q[2] / kLever, q[3] / kLever}; }
Vec4 Scaled(const Vec4& r) { return {r[0], r[1], r[2] / kLever, r[3] / kLever}; }
bool Converged(const Vec4& r) {
  return std::abs(r[0]) <= kForceTolN && std::abs(r[1]) <= kForceTolN &&
         std::abs(r[2]) <= kMomentTolNmm && std::abs(r[3]) <= kMomentTolNmm;
}
}  // namespace

struct PoseSolver::Roll {
  Roll(const WallModel& wall, const robot::Robot& robot, double mu, double s_body) {
    for (int i = 0; i < 3; ++i) {
      const double a = units::Rad(mu + 120.0 * i);
      c[i] = std::cos(a);
      s[i] = std::sin(a);
    }
    for (size_t k = 0; k < robot.roller_offsets_mm.size(); ++k)
      fitting[k] = wall.FittingAt(s_body + robot.roller_offsets_mm[k]);
  }
  std::array<double, 3> c, s;
  std::array<int, kMaxRollers> fitting{};  ///< where each roller's rays start (its route position)
};

PoseSolver::Eval PoseSolver::Evaluate(const network::Pose& pose, const Roll& roll,
                                      const BodyDof& dof,
                                      const std::array<uint32_t, 3>* lifted) const {
  ++tl_evaluations;
  Eval e;
  const network::Frame& f = pose.f;
  // The body frame: the route frame turned about omega = tilt_e1 e2 - tilt_e2 e1, which takes t
  // towards t + tilt_e1 e1 + tilt_e2 e2.
  const Vec3 omega = dof.tilt_e1 * f.e2 - dof.tilt_e2 * f.e1;
  const double angle = omega.norm();
  if (angle > 0) {
    // One rotation matrix (an AngleAxis times a vector builds its matrix, sine and cosine anew
    // each time).
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
    e.body.t = rot * f.t;
    e.body.e1 = rot * f.e1;
    e.body.e2 = rot * f.e2;
  } else {
    e.body = f;
  }
  e.center = pose.p + dof.delta_e1 * f.e1 + dof.delta_e2 * f.e2;
  for (int i = 0; i < 3; ++i) e.u[i] = roll.c[i] * e.body.e1 + roll.s[i] * e.body.e2;
  const Vec3& a = e.body.t;
  Vec3 F = robot_.mass_kg * Vec3(0, 0, -units::kGravity), M = Vec3::Zero();
  const auto& xs = robot_.roller_offsets_mm;
  std::array<double, kMaxRollers> wall_store;
  const std::span<double> wall(wall_store.data(), xs.size());
  const double jump = 0.25 * pose.bore_radius;
  for (int i = 0; i < 3; ++i) {
    auto ray = [&](double x) { return wall_.Ray(e.center + x * a, e.u[i], pose.s + x); };
    for (size_t k = 0; k < xs.size(); ++k)
      wall[k] = wall_.RayIn(roll.fitting[k], e.center + xs[k] * a, e.u[i]);
    // Where the wall under the bar ends (an opening between two rollers: the distance jumps),
    // the bar's edge meets the rim: bisect for the edge on the wall side.
    std::array<RimProbe, ModuleState::kMaxRims> rim_store;
    int nr = 0;
    for (size_t k = 0; k + 1 < xs.size() && nr < ModuleState::kMaxRims; ++k) {
      const double d0 = wall[k], d1 = wall[k + 1];
      const bool f0 = std::isfinite(d0), f1 = std::isfinite(d1);
      if (!f0 && !f1) continue;
      if (f0 && f1 && std::abs(d1 - d0) <= jump) continue;
      // The wall side is the nearer wall; walk from it towards the other roller.
      const bool from0 = f0 && (!f1 || d0 < d1);
      double on = from0 ? xs[k] : xs[k + 1], off = from0 ? xs[k + 1] : xs[k];
      double d_on = from0 ? d0 : d1;
      for (int it = 0; it < 40 && std::abs(off - on) > 1e-7; ++it) {
        const double mid = 0.5 * (on + off), dm = ray(mid);
        if (std::isfinite(dm) && std::abs(dm - d_on) <= jump) {
          on = mid;
          d_on = dm;
        } else {
          off = mid;
        }
      }
      rim_store[nr++] = {on, d_on};
    }
    if (lifted)
      for (size_t k = 0; k < xs.size(); ++k)
        if ((*lifted)[i] >> k & 1) wall[k] = kInf;
    e.mods[i] = SolveModule(robot_, wall, std::span<const RimProbe>(rim_store.data(), nr));
    // Each contact's wall force -N_k u_i acts on the line through it along u_i, which meets the
    // body axis at x_k a: its moment about the centre is x_k a x (-N_k u_i).
    double n = 0, nx = 0;
    for (size_t k = 0; k < xs.size(); ++k) {
      n += e.mods[i].roller_n[k];
      nx += e.mods[i].roller_n[k] * xs[k];
    }
    for (int j = 0; j < e.mods[i].rims; ++j) {
      n += e.mods[i].rim_n[j];
      nx += e.mods[i].rim_n[j] * e.mods[i].rim_x[j];
    }
    F -= n * e.u[i];
    M -= nx * a.cross(e.u[i]);
  }
  e.r = {F.dot(e.body.e1), F.dot(e.body.e2), M.dot(e.body.e1), M.dot(e.body.e2)};
  return e;
}

PoseState PoseSolver::Finish(const network::Pose& pose, double mu_deg, const Eval& e,
                             bool balanced) const {
  PoseState st;
  st.s = pose.s;
  st.fitting = pose.fitting;
  st.center_W = e.center;
  st.body_W = e.body;
  st.u_W = e.u;
  st.modules = e.mods;
  st.climb = e.body.t.z();
  st.balanced = balanced;
  st.force_residual_n = std::max(std::abs(e.r[0]), std::abs(e.r[1]));
  st.moment_residual_nmm = std::max(std::abs(e.r[2]), std::abs(e.r[3]));
  // The dof as the route frame sees it (recovered from the pose, not passed in).
  const Vec3 d = e.center - pose.p;
  st.dof.delta_e1 = st.delta_e1 = d.dot(pose.f.e1);
  st.dof.delta_e2 = st.delta_e2 = d.dot(pose.f.e2);
  const Vec3& a = e.body.t;
  // The tilt: the inverse of Evaluate's turn (the axis a = cos|tau| t + sin|tau| tau/|tau| across
  // it), so that the dof gives this pose back to rounding; the records' tilts towards e1 and e2
  // are the axis's angles in the planes (t, e1) and (t, e2).
  const double a1 = a.dot(pose.f.e1), a2 = a.dot(pose.f.e2), at = a.dot(pose.f.t);
  const double across = std::hypot(a1, a2);
  const double tilt = std::atan2(across, at);
  st.dof.tilt_e1 = across > 0 ? tilt * a1 / across : 0.0;
  st.dof.tilt_e2 = across > 0 ? tilt * a2 / across : 0.0;
  st.tilt_e1_deg = units::Deg(std::atan2(a1, at));
  st.tilt_e2_deg = units::Deg(std::atan2(a2, at));
  // Chassis: nonagon corners between the modules, at both ends and the middle, in the body frame.
  double clear = kInf;
  const int sides = robot_.chassis_sides;
  for (int j = 0; j < sides; ++j) {
    const double ang = units::Rad(mu_deg + 60.0 + 360.0 * j / sides);
    const Vec3 corner =
        robot_.chassis_circumradius_mm * (std::cos(ang) * e.body.e1 + std::sin(ang) * e.body.e2);
    for (double x : {-0.5 * robot_.chassis_length_mm, 0.0, 0.5 * robot_.chassis_length_mm})
      clear = std::min(clear, wall_.Clearance(e.center + x * a + corner, pose.s + x));
  }
  st.chassis_clearance_mm = clear;
  return st;
}

PoseState PoseSolver::At(double s, double mu_deg, const BodyDof& dof) const {
  const CountEvaluations count(evaluations_);
  const network::Pose pose = route_.At(s);
  const Eval e = Evaluate(pose, Roll(wall_, robot_, mu_deg, pose.s), dof);
  return Finish(pose, mu_deg, e, Converged(e.r));
}

PoseState PoseSolver::Solve(double s, double mu_deg, const BodyDof& guess, SolverWarm* warm,
                            bool wide) const {
  const CountEvaluations count(evaluations_);
  const network::Pose pose = route_.At(s);
  // Beyond these the body has fallen: nothing holds it within the bore.
  const double max_offset = pose.bore_radius, max_tilt = kLever * 0.5;
  const Roll roll(wall_, robot_, mu_deg, pose.s);
  auto eval = [&](const Vec4& q) { return Evaluate(pose, roll, ToDof(q)); };
  auto jacobian = [&](const Vec4& q, const Eval& at,
                      const std::array<uint32_t, 3>* lifted = nullptr) {
    Eigen::Matrix4d J;
    for (int j = 0; j < 4; ++j) {
      Vec4 qh = q;
      const double h = 1e-6 * (1 + std::abs(q[j]));
      qh[j] += h;
      J.col(j) = (Scaled(Evaluate(pose, roll, ToDof(qh), lifted).r) - Scaled(at.r)) / h;
    }
    return J;
  };
  // Damped Newton on the scaled residual, the Jacobian by forward differences, kept while it
  // converges (a chord method along the traverse), recomputed when it does not.
  Vec4 q_end = Vec4::Zero();  // where the last successful newton() converged
  Eigen::Matrix4d j_end = Eigen::Matrix4d::Zero();
  bool neutral_seen = false;
  auto newton = [&](Vec4 q, Eigen::Matrix4d J, bool need_j, Eval* out) {
    Eval e = eval(q);
    double norm = Scaled(e.r).norm();
    bool j_here = false;   // J was computed at this q
    neutral_seen = false;  // of this run
    // Progress: a run whose residual falls by less than a tenth over four full Newton steps has
    // stalled in a minimum of |r| that is no equilibrium (the contact set's kinks): give up.
    std::array<double, 4> recent;
    recent.fill(kInf);
    int full_steps = 0;
    for (int it = 0; it < 40; ++it) {
      if (Converged(e.r)) {
        *out = std::move(e);
        q_end = q;
        j_end = J;
        if (warm) {
          warm->jacobian = J;
          warm->valid = true;
        }
        return true;
      }
      if (need_j) {
        J = jacobian(q, e);
        j_here = true;
        need_j = false;
      }
      const Vec4 rs = Scaled(e.r);
      Eigen::FullPivLU<Eigen::Matrix4d> lu(J);
      Vec4 dq;
      bool neutral = false;
      if (lu.rank() == 4 && lu.rcond() > 1e-7) {
        dq = -lu.solve(rs);
      } else {
        // Directions nothing resists (two modules each on one middle roller give no moment
        // about one axis): the least-squares step, and along the null directions towards the
        // centred, untilted body, so that of a family of equilibria the least tilted is taken
        // (docs/model.md §6), whatever the guess.
        const Eigen::JacobiSVD<Eigen::Matrix4d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Vec4 sv = svd.singularValues();
        dq.setZero();
        for (int i = 0; i < 4; ++i) {
          const Vec4 v = svd.matrixV().col(i);
          if (sv[i] > 1e-6 * sv[0]) {
            dq -= v * (svd.matrixU().col(i).dot(rs) / sv[i]);
          } else {
            dq -= v * v.dot(q);
            neutral = true;
            neutral_seen = true;
          }
        }
      }
      // At most a tenth of the bore per step.
      const double cap = 0.1 * pose.bore_radius;
      if (dq.norm() > cap) dq *= cap / dq.norm();
      double t = 1, tn = kInf;
      Eval trial;
      for (int b = 0; b < 12; ++b, t *= 0.5) {
        trial = eval(q + t * dq);
        tn = Scaled(trial.r).norm();
        if (tn < (1 - 1e-4 * t) * norm || (neutral && tn <= norm * (1 + 1e-9) + 1e-12)) break;
      }
      if (!(tn < norm) && !(neutral && tn <= norm * (1 + 1e-9) + 1e-12)) {
        if (!j_here) {  // a stale Jacobian: recompute it here and try again
          need_j = true;
          continue;
        }
        // Newton's direction does not descend (a kink of the contact set): Levenberg-Marquardt
        // steps, more and more damped towards the steepest descent of |r|^2.
        const Eigen::Matrix4d JtJ = J.transpose() * J;
        const Vec4 g = J.transpose() * rs;
        double lam = 1e-4 * (1 + JtJ.trace());
        bool found = false;
        for (int m = 0; m < 8 && !found; ++m, lam *= 10) {
          Vec4 d = -(JtJ + lam * Eigen::Matrix4d::Identity()).ldlt().solve(g);
          if (d.norm() > cap) d *= cap / d.norm();
          trial = eval(q + d);
          tn = Scaled(trial.r).norm();
          if (tn < norm) {
            found = true;
            dq = d;
            t = 1;
          }
        }
        if (!found) return false;  // stuck: no equilibrium from here
      }
      // Broyden's update keeps the Jacobian (superlinear along the traverse); recompute it when
      // progress slows.
      const Vec4 step = t * dq, dr = Scaled(trial.r) - rs;
      if (step.norm() < 1e-10) return false;  // no move left: stuck
      const double ss = step.squaredNorm();
      if (ss > 0) J += (dr - J * step) * step.transpose() / ss;
      need_j = tn > 0.5 * norm;
      j_here = false;
      q += step;
      e = std::move(trial);
      if (!neutral) {
        if (full_steps >= 4 && tn > 0.9 * recent[full_steps % 4]) return false;
        recent[full_steps++ % 4] = tn;
      }
      norm = tn;
      if (std::hypot(q[0], q[1]) > max_offset || std::hypot(q[2], q[3]) > max_tilt) return false;
    }
    return false;
  };
  Eval e;
  const Vec4 q0 = ToQ(guess);
  bool ok = false;
  if (warm && warm->valid) ok = newton(q0, warm->jacobian, false, &e);
  if (!ok) ok = newton(q0, Eigen::Matrix4d::Zero(), true, &e);
  if (!ok && q0.norm() > 0) ok = newton(Vec4::Zero(), Eigen::Matrix4d::Zero(), true, &e);
  // Before concluding that nothing holds the body: starts spread over offsets up to a tenth of
  // the bore and tilts up to 3 degrees around the guess (a fixed sequence: the same answer every
  // run); of the equilibria found, the nearest to the guess (where the body moves to).
  if (!ok && wide) {
    double best = kInf;
    for (int k = 0; k < 24; ++k) {
      const double a1 = std::sin(1.7 * k + 0.3), a2 = std::cos(2.3 * k + 0.1);
      const double b1 = std::sin(3.1 * k + 0.7), b2 = std::cos(1.3 * k + 0.9);
      const double r = 0.1 * pose.bore_radius * (k + 1) / 24.0;
      const double tl = kLever * units::Rad(3.0) * (k + 1) / 24.0;
      const Vec4 start = q0 + Vec4(r * a1, r * a2, tl * b1, tl * b2);
      Eval found;
      if (newton(start, Eigen::Matrix4d::Zero(), true, &found) && (q_end - q0).norm() < best) {
        best = (q_end - q0).norm();
        e = std::move(found);
        ok = true;
      }
    }
  }
  // Of a family of equilibria (directions nothing resists), the least tilted: wherever the
  // guess put the body along them, project it onto the family's member nearest the centred,
  // untilted body and balance again (a few passes, each with a fresh Jacobian), until the move
  // along the family is under kFamilyTol (mm of offset, or of tilt times the 100 mm lever: far
  // below what any record prints; Newton's own residual tolerance leaves ~1e-7 of noise there).
  if (ok) {
    // A bar resists the body's tilt about the axis a x u_i only when it rests on two supports or
    // on a stop; with fewer than two such bars some tilt is unresisted.
    // A support counts when it carries load: a roller touching with no force (where the body
    // turning along the family lifts it) bounds the family on one side only.
    int resisting = 0;
    for (const ModuleState& m : e.mods) {
      int loaded = 0;
      for (int k = 0; k < m.rollers; ++k) loaded += m.roller_n[k] > kLoadedN;
      for (int j = 0; j < m.rims; ++j) loaded += m.rim_n[j] > kLoadedN;
      resisting += loaded >= 2 || m.stop_front_n > kLoadedN || m.stop_rear_n > kLoadedN;
    }
    const bool suspect = neutral_seen || resisting < 2;
    for (int pass = 0; pass < 4 && suspect; ++pass) {
      // A roller touching without load leaves the family open on the side that lifts it, which
      // a difference towards the wall does not see: the family's directions are those of the
      // balance without it (balancing again puts it back where the body presses it).
      std::array<uint32_t, 3> lifted{};
      bool any_lifted = false;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < e.mods[i].rollers; ++k)
          if ((e.mods[i].touching >> k & 1) && !(e.mods[i].roller_n[k] > kLoadedN)) {
            lifted[i] |= 1u << k;
            any_lifted = true;
          }
      const Eigen::Matrix4d Jf = jacobian(q_end, e, any_lifted ? &lifted : nullptr);
      // Only the right singular vectors are needed: the eigenvectors of Jf^T Jf (eigenvalues the
      // squared singular values, ascending; well separated from the null ones, so accurate to
      // rounding), at a fraction of a full SVD's cost.
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(Jf.transpose() * Jf);
      const Vec4 lam = eig.eigenvalues();
      Vec4 dq = Vec4::Zero();
      for (int i = 0; i < 4; ++i)
        if (!(lam[i] > kSoftRatio * kSoftRatio * lam[3])) {
          const Vec4 v = eig.eigenvectors().col(i);
          dq -= v * v.dot(q_end);
        }
      if (dq.norm() < kFamilyTol) break;
      Eval moved;
      const Vec4 projected = q_end + dq;
      const Vec4 q_before = q_end;
      const Eigen::Matrix4d j_before = j_end;
      const SolverWarm warm_before = warm ? *warm : SolverWarm{};
      if (!newton(projected, Jf, false, &moved)) break;
      // Where a change of contact bounds the family (a roller meets the wall as the body turns
      // along it), the projection can land past its end, and balancing again then finds a
      // member no less tilted (elsewhere along the family, or another one): keep the one before.
      if (!(q_end.norm() < q_before.norm())) {
        q_end = q_before;
        j_end = j_before;
        if (warm) *warm = warm_before;
        break;
      }
      e = std::move(moved);
      // Balancing again moved the body off the projected point by less than the tolerance: it
      // is on the family there, and its member nearest the centred body (no fresh pass needed).
      if ((q_end - projected).norm() < kFamilyTol) break;
    }
  }
  if (!ok) {
    // No equilibrium: report the modules at the guessed position, where the robot arrived.
    e = eval(q0);
    if (warm) warm->valid = false;
  }
  return Finish(pose, mu_deg, e, ok);
}

}  // namespace pipeclimb::mechanics
