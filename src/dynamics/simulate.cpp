#include "dynamics/simulate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinematics/paths.h"
#include "mechanics/poses.h"

namespace pipeclimb::dynamics {
namespace {

constexpr double kG = units::kGravity;

// The state has at most 2 + 4 entries (s, v, up to three free outputs and the motor speed):
// sized at run time, stored in place (the integrator's many small vectors never reach the heap).
constexpr int kMaxState = 6;
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxState, 1>;
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxState, kMaxState>;
using Mat3N = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxState>;

// What the dynamics needs at a body-centre station (s in mm).
struct Station {
  double s_mm;
  std::array<double, 3> normal_n;        // from the suspension model
  std::array<double, 3> compression_mm;  // mean of the two linkages
  std::array<double, 3> w;               // ground-speed weights 1 - kappa r cos(theta_i)
  std::array<double, 3> w_design;        // the same for the scheduled drive's design orientation
  double climb;                          // t . z
  double z_mm;                           // height of the body centre
  /// The springs' energy at the pose, U = sum over linkages of k c^2 / 2 (J), and the force the
  /// wall pushes the body back with as it moves on, -dU/ds (N): the slope of U's interpolant.
  double spring_j = 0, spring_force_n = 0;
};

class Table {
 public:
  Table(const network::Route& route, const robot::Robot& robot, const mechanics::WallModel& wall,
        double mu, double design_mu, double step, double stop_s) {
    mechanics::PoseSolver solver(route, robot, wall);
    std::vector<double> stations;
    for (double s : mechanics::Stations(route, robot, step))
      if (s < stop_s) stations.push_back(s);
    // The last pose before the stop (the verdicts locate it to 0.01 mm).
    if (!stations.empty() && std::isfinite(stop_s) && stop_s - 0.01 > stations.back())
      stations.push_back(stop_s - 0.01);
    if (stations.empty()) return;
    mechanics::OrientationEnvelope env = mechanics::ComputeEnvelope(solver, stations, mu);
    for (const auto& p : env.poses) {
      network::Pose pose = route.At(p.s);
      Station st;
      st.s_mm = p.s;
      // Ground-speed weights averaged over the module's length: a track touches the wall along
      // it, so entering a bend its speed changes over one module length, not in a jump.
      const int kSub = 31;
      const double L = robot.module_length_mm;
      const double k_spring = robot.spring_rate_n_per_mm;
      for (int i = 0; i < 3; ++i) {
        st.normal_n[i] = p.modules[i].normal_n, st.w[i] = 0, st.w_design[i] = 0;
        const double cf = p.modules[i].c_front, cr = p.modules[i].c_rear;
        st.compression_mm[i] = 0.5 * (cf + cr);
        st.spring_j += 1e-3 * 0.5 * k_spring * (cf * cf + cr * cr);  // N mm -> J
      }
      for (int k = 0; k < kSub; ++k) {
        network::Pose q = route.At(p.s - 0.5 * L + L * (k + 0.5) / kSub);
        auto u = kinematics::ModuleDirections(q.f, mu);
        auto ud = kinematics::ModuleDirections(q.f, design_mu);
        for (int i = 0; i < 3; ++i) {
          st.w[i] += (1 - q.curvature * q.bore_radius * u[i].dot(q.normal)) / kSub;
          st.w_design[i] += (1 - q.curvature * q.bore_radius * ud[i].dot(q.normal)) / kSub;
        }
      }
      st.climb = pose.f.t.z();
      st.z_mm = pose.p.z();
      rows_.push_back(st);
    }
  }
  // Cubic Hermite interpolation in s with centred-difference slopes (Catmull-Rom on the uneven
  // station spacing): C1, so the implicit integrator's Newton sees no kinks at the stations.
  Station At(double s_mm) const {
    // Beyond the table: the end pose, its push-back the interpolant's slope there (no jump).
    auto end = [&](size_t k) {
      Station r = rows_[k];
      r.spring_force_n = -1e3 * RowSlope(k, [](const Station& x) { return x.spring_j; });
      return r;
    };
    if (s_mm <= rows_.front().s_mm) return end(0);
    if (s_mm >= rows_.back().s_mm) return end(rows_.size() - 1);
    auto it = std::upper_bound(rows_.begin(), rows_.end(), s_mm,
                               [](double v, const Station& r) { return v < r.s_mm; });
    const size_t j = static_cast<size_t>(it - rows_.begin());  // rows_[j-1] <= s < rows_[j]
    const Station& a = rows_[j - 1];
    const Station& b = rows_[j];
    const double h = b.s_mm - a.s_mm, t = (s_mm - a.s_mm) / h;
    const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
    const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
    // Their derivatives in t.
    const double d00 = 6 * t * (t - 1), d10 = (1 - t) * (1 - 3 * t);
    const double d01 = 6 * t * (1 - t), d11 = t * (3 * t - 2);
    auto slope = [&](size_t k, auto get) { return RowSlope(k, get); };
    auto interp = [&](auto get) {
      return h00 * get(a) + h10 * h * slope(j - 1, get) + h01 * get(b) + h11 * h * slope(j, get);
    };
    Station o;
    o.s_mm = s_mm;
    for (int i = 0; i < 3; ++i) {
      o.normal_n[i] = std::max(0.0, interp([i](const Station& r) { return r.normal_n[i]; }));
      o.compression_mm[i] = interp([i](const Station& r) { return r.compression_mm[i]; });
      o.w[i] = interp([i](const Station& r) { return r.w[i]; });
      o.w_design[i] = interp([i](const Station& r) { return r.w_design[i]; });
    }
    o.climb = interp([](const Station& r) { return r.climb; });
    o.z_mm = interp([](const Station& r) { return r.z_mm; });
    auto spring = [](const Station& r) { return r.spring_j; };
    o.spring_j = interp(spring);
    // -dU/ds of the same interpolant (J/mm -> N: x 1e3), so that its work is -delta U.
    const double dU = (d00 * a.spring_j + d10 * h * slope(j - 1, spring) + d01 * b.spring_j +
                       d11 * h * slope(j, spring)) /
                      h;
    o.spring_force_n = -1e3 * dU;
    return o;
  }
  const std::vector<Station>& rows() const { return rows_; }

 private:
  template <class Get>
  double RowSlope(size_t k, Get get) const {  // d/ds at row k (one-sided at the ends)
    const size_t lo = k > 0 ? k - 1 : k, hi = k + 1 < rows_.size() ? k + 1 : k;
    return (get(rows_[hi]) - get(rows_[lo])) / (rows_[hi].s_mm - rows_[lo].s_mm);
  }
  std::vector<Station> rows_;
};

}  // namespace

void AddTrainWork(const robot::Robot& robot, double p, double h, Energy* e) {
  const double pm = p >= 0 ? p / robot.gear_efficiency_forward : p * robot.gear_efficiency_back;
  (pm >= 0 ? e->motor_driving_j : e->motor_fed_back_j) += std::abs(pm) * h;
  e->gear_loss_j += (pm - p) * h;
  e->motor_j = e->motor_driving_j - e->motor_fed_back_j;
}

void CloseRun(const SimOptions& opt, double t, double s_mm, double start_s_mm, SimSummary* sum) {
  if (!sum->completed && !sum->stopped) {
    sum->traverse_time_s = t;
    sum->stalled = true;
  }
  if (sum->stopped) sum->stop_reason = opt.stop_reason;
  sum->stop_s_mm = sum->stopped ? opt.stop_s_mm : s_mm;
  sum->distance_mm = std::min(s_mm, sum->stop_s_mm) - start_s_mm;
}

double Energy::BalanceError() const {
  if (motor_j == 0) return 0;
  return (motor_j - gear_loss_j - potential_j - kinetic_j - slip_j - rolling_j - spring_j -
          damping_j - contact_j) /
         motor_j;
}

SimResult Simulate(const network::Route& route, const robot::Robot& robot,
                   const mechanics::WallModel& wall, double mu_deg, const SimOptions& opt) {
  const kinematics::Timeline tl = kinematics::MakeTimeline(route, robot);
  const Table table(route, robot, wall, mu_deg, opt.design_mu_deg, opt.station_step_mm,
                    opt.stop_s_mm);
  const double m = robot.mass_kg;
  const double rho = 0.5e-3 * robot.sprocket_diameter_mm;  // m
  const double I = robot.output_inertia_kg_m2;
  const double mu_f = robot.friction_coefficient;
  const double vc = 1e-3 * robot.creep_speed_mm_s;  // m/s
  const double crr = robot.rolling_resistance_coefficient;
  const double w_out = robot.OutputRadPerS();  // nominal output speed

  PC_DEMAND(!(opt.dc_motor && opt.layout == Layout::kScheduled),
            "the scheduled drive has three speed-controlled motors: no DC motor line");
  DriveMap drive = MakeDrive(opt.layout, robot, opt.cascade_z, Eigen::Vector3d::Constant(w_out));
  const double wu_nom = units::RadPerS(robot.input_rpm);
  const Eigen::Vector3d omega_p = drive.Particular();
  // Generalised speeds z: the free output motions (null space of C), and with a DC motor also the
  // input speed itself: omega = E z (+ omega_p for a speed source).
  Mat3N E = drive.free;
  if (opt.dc_motor) {
    E.conservativeResize(3, drive.free.cols() + 1);
    E.rightCols(drive.free.cols()) = drive.free;
    E.col(0) = omega_p / wu_nom;  // outputs per unit input speed
  }
  const Mat3N Fr = E;
  const int nq = static_cast<int>(E.cols());
  const bool prescribed = nq == 0;
  MatN M = I * E.transpose() * E;
  if (opt.dc_motor) M(0, 0) += robot.motor_inertia_kg_m2;
  MatN Mq_inv;
  if (nq > 0) Mq_inv = M.inverse();
  const double wnl = units::RadPerS(robot.motor_no_load_rpm);
  auto motor_torque = [&](double wu) { return robot.motor_stall_torque_nm * (1 - wu / wnl); };

  // State x = [s (m), v (m/s), q (free output coordinates)].
  const int nx = 2 + nq;
  auto omega_of = [&](const VecN& x, const Station& st) -> Eigen::Vector3d {
    if (opt.layout == Layout::kScheduled)
      return w_out * Eigen::Vector3d(st.w_design[0], st.w_design[1], st.w_design[2]);
    if (prescribed) return omega_p;
    if (opt.dc_motor) return Fr * x.tail(nq);
    return omega_p + Fr * x.tail(nq);
  };
  struct Eval {
    VecN f;
    Eigen::Vector3d omega, force, slip, ground;
    double rolling = 0;
    // Slopes of the traction and rolling laws at this state: d force_i / d slip_i and
    // d rolling / d v (for the integrator's Jacobian).
    Eigen::Vector3d dforce;
    double drolling = 0;
    Station st;
  };
  auto eval = [&](const VecN& x) {
    Eval e;
    e.st = table.At(1e3 * x[0]);
    const double v = x[1];
    e.omega = omega_of(x, e.st);
    double sum_n = 0, push = 0;
    for (int i = 0; i < 3; ++i) {
      e.ground[i] = v * e.st.w[i];
      e.slip[i] = rho * e.omega[i] - e.ground[i];
      const double th = std::tanh(e.slip[i] / vc);
      e.force[i] = mu_f * e.st.normal_n[i] * th;
      e.dforce[i] = mu_f * e.st.normal_n[i] * (1 - th * th) / vc;
      push += e.force[i] * e.st.w[i];
      sum_n += e.st.normal_n[i];
    }
    const double tv = std::tanh(v / vc);
    e.rolling = crr * sum_n * tv;
    e.drolling = crr * sum_n * (1 - tv * tv) / vc;
    e.f.resize(nx);
    e.f[0] = v;
    e.f[1] = (push - m * kG * e.st.climb - e.rolling + e.st.spring_force_n) / m;
    if (nq > 0) {
      VecN Q = Fr.transpose() * (-rho * e.force);
      if (opt.dc_motor) Q[0] += motor_torque(x[2]);
      e.f.tail(nq) = Mq_inv * Q;
    }
    return e;
  };

  SimResult res;
  SimSummary& sum = res.summary;
  sum.kinematic_time_s = tl.traverse_time_s;
  if (table.rows().size() < 2) {  // it cannot enter: no traverse, no traction figures
    sum.stopped = true;
    sum.stop_s_mm = tl.start_s_mm;
    sum.stop_reason = opt.stop_reason;
    sum.climb_margin = std::numeric_limits<double>::quiet_NaN();
    return res;
  }
  VecN x = VecN::Zero(nx);
  x[0] = 1e-3 * tl.start_s_mm;
  // A running start: outputs at the nominal speed and the body moving at the no-slip speed, as
  // when the robot enters the route from the pipe before it (a start from rest would add a
  // launch transient to every slip figure).
  x[1] = rho * w_out;
  if (opt.dc_motor) {
    x[2] = wu_nom;  // motor at the nominal speed, free modes at rest
  } else if (nq > 0) {
    x.tail(nq) =
        Fr.completeOrthogonalDecomposition().solve(Eigen::Vector3d::Constant(w_out) - omega_p);
  }
  const bool stops = opt.stop_s_mm < tl.end_s_mm;
  const double s_end = 1e-3 * (stops ? table.rows().back().s_mm : tl.end_s_mm);
  const double t_max = opt.time_limit_factor * std::max(tl.traverse_time_s, 1.0);
  const double dt = opt.dt_s;
  Eval cur = eval(x);
  double t = 0;
  BendMeter bends(route, robot);
  auto meter = [&](double h, const Eval& e) {
    std::array<double, 3> u;
    for (int i = 0; i < 3; ++i) u[i] = 1e3 * rho * e.omega[i];
    bends.Add(h, 1e3 * x[0], u, e.st.compression_mm, e.st.normal_n);
  };
  meter(0, cur);
  std::array<double, 3> slip2{};
  auto record = [&](const Eval& e, double power, double v) {
    if (!opt.record) return;
    Sample smp;
    smp.t_s = t;
    smp.s_mm = 1e3 * x[0];
    smp.v_mm_s = 1e3 * v;
    for (int i = 0; i < 3; ++i) {
      smp.u_mm_s[i] = 1e3 * rho * e.omega[i];
      smp.g_mm_s[i] = 1e3 * e.ground[i];
      smp.slip_mm_s[i] = 1e3 * e.slip[i];
      smp.force_n[i] = e.force[i];
      smp.normal_n[i] = e.st.normal_n[i];
      smp.compression_mm[i] = e.st.compression_mm[i];
    }
    smp.motor_power_w = power;
    smp.spring_force_n = e.st.spring_force_n;
    const double wu = opt.dc_motor ? x[2] : wu_nom;
    smp.motor_torque_nm = power / wu;
    smp.motor_rpm = wu * 60 / (2 * M_PI);
    res.series.push_back(smp);
  };
  record(cur, 0, x[1]);
  // d f / d y at y (ey = eval(y)): the column in s by a forward difference (the station moves:
  // poses, weights, climb), the columns in v and in the output coordinates in closed form with
  // the station fixed. Newton stops on the residual, never on the Jacobian, so a Jacobian error
  // would cost iterations, not change the step's result.
  const double dmotor = -robot.motor_stall_torque_nm / wnl;  // d motor torque / d input speed
  auto dfdy = [&](const VecN& y, const Eval& ey) {
    MatN A(nx, nx);
    VecN yp = y;
    const double d = 1e-8 * std::max(1.0, std::abs(y[0]));
    yp[0] += d;
    A.col(0) = (eval(yp).f - ey.f) / d;
    // (The scheduled drive has no free coordinates: its outputs' speeds are the station's.)
    const Eigen::Vector3d w(ey.st.w[0], ey.st.w[1], ey.st.w[2]);
    const Eigen::Vector3d gw = ey.dforce.cwiseProduct(w);
    VecN dv = VecN::Zero(nx);
    dv[0] = 1;
    dv[1] = (-gw.dot(w) - ey.drolling) / m;
    if (nq > 0) dv.tail(nq) = Mq_inv * (rho * (Fr.transpose() * gw));
    A.col(1) = dv;
    for (int j = 0; j < nq; ++j) {
      const Eigen::Vector3d dslip = rho * Fr.col(j);
      VecN dz = VecN::Zero(nx);
      dz[1] = gw.dot(dslip) / m;
      VecN dQ = -rho * (Fr.transpose() * ey.dforce.cwiseProduct(dslip));
      if (opt.dc_motor && j == 0) dQ[0] += dmotor;
      dz.tail(nq) = Mq_inv * dQ;
      A.col(2 + j) = dz;
    }
    return A;
  };
  // One backward-Euler step of size h: y - x - h f(y) = 0. Its first row is linear, s = x_s +
  // h v, so s is eliminated and Newton runs on u = (v, outputs) alone: s moves with v, by h dv,
  // instead of being a free unknown a whole step v h away (where the normal forces' curvature in
  // s made the full Newton step overshoot and the line search crawl). A backtracking line search
  // on the scaled residual (the traction law saturates). False when it does not converge.
  const int nu = nx - 1;
  VecN scale(nu);  // of the residual's rows: v (m/s), the outputs (rad/s)
  scale << 1e-3, VecN::Constant(nq, 1e-2);
  auto residual = [&](double h, const VecN& y, const Eval& ey) {
    return VecN(y.tail(nu) - x.tail(nu) - h * ey.f.tail(nu));
  };
  auto merit = [&](const VecN& G) { return (G.array() / scale.array()).matrix().squaredNorm(); };
  auto solve = [&](double h, VecN& y, Eval& ey) {
    auto at = [&](const VecN& u) {  // the state for u, s from the first row
      VecN yy(nx);
      yy[0] = x[0] + h * u[0];
      yy.tail(nu) = u;
      return yy;
    };
    VecN u = x.tail(nu);
    y = at(u);
    ey = eval(y);
    VecN G = residual(h, y, ey);
    double phi = merit(G);
    for (int it = 0; it < 40; ++it) {
      if (phi < 1e-14) return true;  // |G| below 1e-7 of its scale
      const MatN A = dfdy(y, ey);
      // d G / d u = I - h (d f / d u + d f / d s h e_v), on the rows and columns of u.
      MatN Bu = A.bottomRightCorner(nu, nu);
      Bu.col(0) += h * A.col(0).tail(nu);
      const MatN J = MatN::Identity(nu, nu) - h * Bu;
      const VecN step = J.partialPivLu().solve(-G);
      double lam = 1;
      bool moved = false;
      for (int b = 0; b < 30 && !moved; ++b, lam *= 0.5) {
        const VecN ut = u + lam * step;
        const VecN yt = at(ut);
        Eval et = eval(yt);
        const VecN Gt = residual(h, yt, et);
        const double pt = merit(Gt);
        if (pt < (1 - 1e-4 * lam) * phi) {
          u = ut;
          y = yt;
          ey = et;
          G = Gt;
          phi = pt;
          moved = true;
        }
      }
      if (!moved) return phi < 1e-10;
    }
    return phi < 1e-10;
  };
  double h = dt;
  // Stall detection: less than a fifth of the nominal progress over a second of robot time.
  double check_t = 1.0, check_s = x[0];
  const double v_nom = rho * w_out;
  while (t < t_max) {
    if (t >= check_t) {
      if (x[0] - check_s < 0.2 * v_nom * 1.0) break;
      check_t = t + 1.0;
      check_s = x[0];
    }
    VecN y;
    Eval ey;
    if (!solve(h, y, ey)) {
      if (h > dt / 1024) {
        h *= 0.5;  // take it in smaller steps
        continue;
      }
      // Accept the best point found rather than stop the run (reported as a balance error).
    }
    const double step_h = h;
    h = std::min(dt, 2 * h);
    // Energy over the step (implicit rectangle rule, consistent with the integrator).
    const double v_new = y[1];
    double power = 0;
    if (opt.dc_motor) power = motor_torque(y[2]) * y[2];
    for (int i = 0; i < 3; ++i) {
      const double tau = I * (ey.omega[i] - cur.omega[i]) / step_h + rho * ey.force[i];
      if (!opt.dc_motor) power += tau * ey.omega[i];
      sum.energy.slip_j += ey.force[i] * ey.slip[i] * step_h;
      slip2[i] += ey.slip[i] * ey.slip[i] * step_h;
      sum.max_slip_mm_s[i] = std::max(sum.max_slip_mm_s[i], std::abs(1e3 * ey.slip[i]));
      sum.lost_mm += 1e3 * ey.slip[i] / 3 * step_h;
    }
    // Through the gear train (a speed source: the outputs' power is what it passes on; the DC
    // motor's line acts on a lossless train, docs/model.md §5).
    sum.energy.output_j += power * step_h;
    if (opt.dc_motor) {
      (power >= 0 ? sum.energy.motor_driving_j : sum.energy.motor_fed_back_j) +=
          std::abs(power) * step_h;
    } else {
      // The scheduled drive: three motors, each with its own train.
      std::array<double, 3> p_out{};
      if (opt.layout == Layout::kScheduled) {
        for (int i = 0; i < 3; ++i)
          p_out[i] = (I * (ey.omega[i] - cur.omega[i]) / step_h + rho * ey.force[i]) * ey.omega[i];
      } else {
        p_out[0] = power;
      }
      for (double p : p_out) AddTrainWork(robot, p, step_h, &sum.energy);
    }
    sum.energy.motor_j = sum.energy.motor_driving_j - sum.energy.motor_fed_back_j;
    sum.energy.rolling_j += ey.rolling * v_new * step_h;
    sum.energy.potential_j += m * kG * 1e-3 * (ey.st.z_mm - cur.st.z_mm);
    sum.energy.spring_j += ey.st.spring_j - cur.st.spring_j;
    sum.energy.spring_work_j += -ey.st.spring_force_n * v_new * step_h;
    sum.energy.kinetic_j += 0.5 * m * (v_new * v_new - x[1] * x[1]) +
                            0.5 * I * (ey.omega.squaredNorm() - cur.omega.squaredNorm());
    if (opt.dc_motor)
      sum.energy.kinetic_j += 0.5 * robot.motor_inertia_kg_m2 * (y[2] * y[2] - x[2] * x[2]);
    const double s_old = x[0];
    x = y;
    cur = ey;
    t += step_h;
    record(cur, power, v_new);
    meter(step_h, cur);
    ++sum.steps;
    if (x[0] >= s_end) {
      // The crossing time within the step.
      double frac = (s_end - s_old) / (x[0] - s_old);
      sum.traverse_time_s = t - dt + frac * step_h;
      sum.completed = !stops;
      sum.stopped = stops;
      break;
    }
  }
  CloseRun(opt, t, 1e3 * x[0], tl.start_s_mm, &sum);
  sum.bends = bends.Finish();
  for (int i = 0; i < 3; ++i) sum.rms_slip_mm_s[i] = 1e3 * std::sqrt(slip2[i] / std::max(t, 1e-12));
  // Static climbing margin of this layout along the route.
  sum.climb_margin = std::numeric_limits<double>::infinity();
  for (const Station& st : table.rows()) {
    if (st.climb <= 1e-6) continue;
    const auto& n = st.normal_n;
    double cap;
    switch (opt.layout) {
      case Layout::k3ood:
        cap = 3 * mu_f * std::min({n[0], n[1], n[2]});
        break;
      case Layout::kCascade: {
        int z = opt.cascade_z;
        cap = 4 * std::min({0.5 * mu_f * n[z], mu_f * n[(z + 1) % 3], mu_f * n[(z + 2) % 3]});
        break;
      }
      default:
        cap = mu_f * (n[0] + n[1] + n[2]);
    }
    double need = m * kG * st.climb + crr * (n[0] + n[1] + n[2]);
    sum.climb_margin = std::min(sum.climb_margin, cap / need);
  }
  return res;
}

}  // namespace pipeclimb::dynamics
