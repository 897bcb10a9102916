#include <catch2/catch.hpp>
#include <cmath>

#include "dynamics/simulate.h"
#include "kinematics/paths.h"
#include "mechanics/suspension.h"
#include "pcf/pcf.h"
#include "support/test_networks.h"

using namespace pipeclimb;
using namespace pipeclimb::dynamics;
using network::Route;

namespace {

Route Paper() {
  return Route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/mpc3-paper.json")));
}

SimResult Run(const Route& route, const robot::Robot& robot, double mu, Layout layout,
              double dt = 0.01, double design_mu = 0) {
  mechanics::WallModel wall(route, nullptr, mechanics::WallMode::kAuto);
  SimOptions o;
  o.layout = layout;
  o.dt_s = dt;
  o.design_mu_deg = design_mu;
  return Simulate(route, robot, wall, mu, o);
}

robot::Robot With(const std::string& json) {
  return robot::ReadRobot(R"({"format": "pipeclimb-robot/1", )" + json + "}", "t.json");
}

// Mean of a per-sample quantity over samples with s in [a, b].
template <typename F>
double MeanOver(const SimResult& r, double a, double b, F f) {
  double sum = 0;
  int n = 0;
  for (const auto& smp : r.series)
    if (smp.s_mm >= a && smp.s_mm <= b) {
      sum += f(smp);
      ++n;
    }
  REQUIRE(n > 0);
  return sum / n;
}

}  // namespace

TEST_CASE("The 3-OOD's side gears reduce to its output map; equal static torques (P 1-7)",
          "[dynamics]") {
  const robot::Robot& r = robot::DefaultRobot();
  SideGearModel sg(r);
  const double wu = r.input_rpm * 2 * M_PI / 60;
  // Any outputs with O1 + O2 + O3 = 3 j w_u / k come from side gears meeting the ring constraints.
  Eigen::Vector3d out(0.9, 1.4, 0);
  out[2] = 3 * r.output_ratio_j * wu / r.reduction_k - out[0] - out[1];
  auto w = sg.SideGears(out, wu);
  CHECK((sg.ring * w - Eigen::Vector3d::Constant(2 * wu / r.reduction_k)).norm() < 1e-12);
  CHECK((sg.outputs * w - out).norm() < 1e-12);
  // (P 3): O1 = 2 j w_u / k - j (w2 + w4) / 2.
  CHECK(out[0] ==
        Approx(2 * r.output_ratio_j * wu / r.reduction_k - r.output_ratio_j * (w[1] + w[3]) / 2));
  // Outputs whose sum is wrong are not reachable.
  CHECK_THROWS(sg.SideGears(Eigen::Vector3d(1, 1, 1), wu));
  // One internal mode: side-gear motions that move neither a ring nor an output.
  Eigen::Matrix<double, 6, 6> A;
  A << sg.ring, sg.outputs;
  Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(A);
  CHECK(lu.dimensionOfKernel() == 1);
  // The output-level map has the same constraint.
  DriveMap d = MakeDrive(Layout::k3ood, r);
  CHECK((d.C * out - d.b).norm() < 1e-12);
  CHECK(d.free.cols() == 2);
  // Static torques with no inertia: k tau_u / (3 j) on every output (P 6).
  Eigen::Vector3d tau = sg.StaticTorques(0.3);
  for (int i = 0; i < 3; ++i) CHECK(tau[i] == Approx(r.reduction_k * 0.3 / (3 * r.output_ratio_j)));
  // Power in = power out for any admissible outputs.
  CHECK(tau.dot(out) == Approx(0.3 * wu));
}

TEST_CASE("3-OOD on the paper network: bend speeds, traverse time, slip and energy", "[dynamics]") {
  Route route = Paper();
  const robot::Robot& r = robot::DefaultRobot();
  for (double mu : {0.0, 30.0, 60.0}) {
    SimResult res = Run(route, r, mu, Layout::k3ood);
    REQUIRE(res.summary.completed);
    kinematics::Timeline tl = kinematics::MakeTimeline(route, r);
    kinematics::OrientationPaths paths = kinematics::ComputePaths(route, r, tl, mu);
    // Steady state in the middles of the elbow and the return: the no-slip ratios of MODEL §3
    // applied to the mean track speed (the common slip), within 0.5 %.
    for (auto [fit, s] : {std::pair{1, 879.0}, std::pair{3, 2216.0}}) {
      for (int i = 0; i < 3; ++i) {
        double u = MeanOver(res, s - 20, s + 20, [i](const Sample& x) { return x.u_mm_s[i]; });
        double mean = MeanOver(res, s - 20, s + 20, [](const Sample& x) {
          return (x.u_mm_s[0] + x.u_mm_s[1] + x.u_mm_s[2]) / 3;
        });
        double want = mean * paths.fittings[fit].tracks[i].speed_ratio;
        INFO("mu " << mu << " route[" << fit << "] track " << i);
        CHECK(u == Approx(want).epsilon(0.005));
      }
    }
    // The difference from the kinematic time is the slip: the tracks' lead over the body.
    double dt_slip = res.summary.lost_mm / tl.body_speed_mm_s;
    CHECK(res.summary.traverse_time_s - tl.traverse_time_s == Approx(dt_slip).epsilon(0.02));
    CHECK(std::abs(res.summary.energy.BalanceError()) < 0.01);
  }
  // With ample friction the traverse takes the kinematic 56.2 s.
  SimResult ample =
      Run(route, With(R"("traction": {"friction_coefficient": 3.0})"), 30, Layout::k3ood);
  CHECK(ample.summary.traverse_time_s == Approx(ample.summary.kinematic_time_s).epsilon(0.005));
}

TEST_CASE("Halving the step changes the summary by under 0.1 %", "[dynamics]") {
  Route route = Paper();
  SimResult a = Run(route, robot::DefaultRobot(), 30, Layout::k3ood, 0.01);
  SimResult b = Run(route, robot::DefaultRobot(), 30, Layout::k3ood, 0.005);
  CHECK(b.summary.traverse_time_s == Approx(a.summary.traverse_time_s).epsilon(0.001));
  CHECK(b.summary.energy.motor_j == Approx(a.summary.energy.motor_j).epsilon(0.001));
  CHECK(b.summary.energy.rolling_j == Approx(a.summary.energy.rolling_j).epsilon(0.001));
  CHECK(b.summary.lost_mm == Approx(a.summary.lost_mm).epsilon(0.001));
  CHECK(b.summary.energy.slip_j == Approx(a.summary.energy.slip_j).epsilon(0.001));
  for (int i = 0; i < 3; ++i) {
    CHECK(b.summary.rms_slip_mm_s[i] == Approx(a.summary.rms_slip_mm_s[i]).epsilon(0.001));
    CHECK(b.summary.max_slip_mm_s[i] == Approx(a.summary.max_slip_mm_s[i]).epsilon(0.001));
  }
}

TEST_CASE("Cascade: output Z slips most in the climb; two thirds of the climbing capacity",
          "[dynamics]") {
  Route route = Paper();
  SimResult c = Run(route, robot::DefaultRobot(), 0, Layout::kCascade);
  double z = MeanOver(c, 150, 450, [](const Sample& x) { return x.slip_mm_s[0]; });
  double xb = MeanOver(c, 150, 450, [](const Sample& x) { return x.slip_mm_s[1]; });
  double yc = MeanOver(c, 150, 450, [](const Sample& x) { return x.slip_mm_s[2]; });
  CHECK(z >= 1.5 * xb);
  CHECK(z >= 1.5 * yc);
  CHECK(std::abs(c.summary.energy.BalanceError()) < 0.01);
  // Raise the mass until the robot stalls in a vertical pipe.
  Route riser = pipeclimb::testing::BuildRoute(pipeclimb::testing::NetworkJson(
      R"([{"type": "pipe", "length_mm": 400}])", R"({"id_mm": 276})"));
  auto stall_mass = [&](Layout layout) {
    double lo = 1, hi = 20;
    for (int it = 0; it < 14; ++it) {
      double m = 0.5 * (lo + hi);
      robot::Robot r = With(R"("mass_kg": )" + std::to_string(m));
      mechanics::WallModel wall(riser, nullptr, mechanics::WallMode::kAuto);
      SimOptions o;
      o.layout = layout;
      o.record = false;
      o.time_limit_factor = 3;
      (Simulate(riser, r, wall, 0, o).summary.completed ? lo : hi) = m;
    }
    return lo;
  };
  double m3 = stall_mass(Layout::k3ood), mc = stall_mass(Layout::kCascade);
  INFO("3-OOD stalls at " << m3 << " kg, cascade at " << mc << " kg");
  CHECK(mc / m3 == Approx(2.0 / 3.0).epsilon(0.05));
}

TEST_CASE("Locked drive fights itself in bends; scheduled slips off its design orientation",
          "[dynamics]") {
  Route route = Paper();
  SimResult locked = Run(route, robot::DefaultRobot(), 0, Layout::kLocked);
  SimResult ood = Run(route, robot::DefaultRobot(), 0, Layout::k3ood);
  // Middle of the return: A is the inner track (pushes), B and C outer (brake).
  CHECK(MeanOver(locked, 2196, 2236, [](const Sample& x) { return x.force_n[0]; }) > 0);
  CHECK(MeanOver(locked, 2196, 2236, [](const Sample& x) { return x.force_n[1]; }) < 0);
  CHECK(MeanOver(locked, 2196, 2236, [](const Sample& x) { return x.force_n[2]; }) < 0);
  // The ratio of the two slip losses is the creep speed's (next test): that the locked drive
  // loses energy to slip and the 3-OOD, in the Coulomb limit, none.
  CHECK(locked.summary.energy.slip_j > ood.summary.energy.slip_j);
  CHECK(std::abs(locked.summary.energy.BalanceError()) < 0.01);
  SimResult on = Run(route, robot::DefaultRobot(), 0, Layout::kScheduled, 0.01, 0);
  SimResult off = Run(route, robot::DefaultRobot(), 30, Layout::kScheduled, 0.01, 0);
  CHECK(on.summary.energy.slip_j < 2 * ood.summary.energy.slip_j);
  CHECK(off.summary.energy.slip_j > 10 * on.summary.energy.slip_j);
}

TEST_CASE("DC motor line: slows under load, energy closes", "[dynamics]") {
  Route route = Paper();
  mechanics::WallModel wall(route, nullptr, mechanics::WallMode::kAuto);
  SimOptions o;
  o.dc_motor = true;
  for (Layout l : {Layout::k3ood, Layout::kCascade, Layout::kLocked}) {
    o.layout = l;
    SimResult r = Simulate(route, robot::DefaultRobot(), wall, 30, o);
    REQUIRE(r.summary.completed);
    CHECK(std::abs(r.summary.energy.BalanceError()) < 0.01);
    // The motor line: in the vertical climb it runs slower than in the last horizontal run.
    double climb = MeanOver(r, 200, 450, [](const Sample& x) { return x.motor_rpm; });
    double flat = MeanOver(r, 1250, 1500, [](const Sample& x) { return x.motor_rpm; });
    const auto& rb = robot::DefaultRobot();
    CHECK(climb < flat);
    CHECK(flat < rb.motor_no_load_rpm);
    // tau = stall (1 - w / no_load): the torque it delivers in the climb matches its speed.
    double torque = MeanOver(r, 200, 450, [](const Sample& x) { return x.motor_torque_nm; });
    CHECK(torque ==
          Approx(rb.motor_stall_torque_nm * (1 - climb / rb.motor_no_load_rpm)).epsilon(0.02));
  }
  o.layout = Layout::kScheduled;
  CHECK_THROWS_AS(Simulate(route, robot::DefaultRobot(), wall, 30, o),
                  InternalError);  // the CLI refuses it first
}

TEST_CASE("The suspension pushes back along the pipe: -dU/ds, and its energy in the balance",
          "[dynamics][spring]") {
  // Entering a bend the modules compress: the springs' energy U rises and the wall pushes the body
  // back with -dU/ds; leaving it gives the energy back. In a straight of one bore U is constant.
  Route route = Paper();
  const robot::Robot& r = robot::DefaultRobot();
  mechanics::WallModel wall(route, nullptr, mechanics::WallMode::kAuto);
  mechanics::PoseSolver solver(route, r, wall);
  // U from the poses themselves, independently of the simulation's table.
  auto U = [&](double s, double mu) {
    const mechanics::PoseState p = solver.Solve(s, mu);
    REQUIRE(p.balanced);
    double u = 0;
    for (const auto& m : p.modules)
      u += 0.5 * r.spring_rate_n_per_mm * (m.c_front * m.c_front + m.c_rear * m.c_rear);
    return 1e-3 * u;  // J
  };
  for (double mu : {0.0, 30.0}) {
    INFO("mu " << mu);
    SimResult full = Run(route, r, mu, Layout::k3ood);
    REQUIRE(full.summary.completed);
    double lo = 0, hi = 0, riser = 0;
    for (const Sample& x : full.series) {
      lo = std::min(lo, x.spring_force_n);
      hi = std::max(hi, x.spring_force_n);
      if (x.s_mm > 150 && x.s_mm < 300) riser = std::max(riser, std::abs(x.spring_force_n));
    }
    CHECK(riser < 1e-9);  // the vertical riser: every linkage at its 1.25 mm preload
    // The issue's audit: about 7 N either way at the bends' ends (a quarter of the weight).
    CHECK(lo < -3.0);
    CHECK(lo > -15.0);
    CHECK(hi > 3.0);
    CHECK(hi < 15.0);
    // Stopped in the middle of the elbow: the energy gained there is U(879) - U(start) of the
    // poses, the robot did that work against the push-back, and the balance closes with it (it
    // would be off by spring_J / motor_J, 0.5-0.7 % of the motor's work or 1.1-1.5 % of the
    // outputs', without the force or without the term).
    SimOptions o;
    o.stop_s_mm = 879;
    o.stop_reason = "test";
    const SimResult half = Simulate(route, r, wall, mu, o);
    REQUIRE(half.summary.stopped);
    const kinematics::Timeline tl = kinematics::MakeTimeline(route, r);
    const double gained = U(879 - 0.01, mu) - U(tl.start_s_mm, mu);
    const Energy& e = half.summary.energy;
    CHECK(e.spring_j == Approx(gained).epsilon(0.01));
    CHECK(e.spring_work_j == Approx(e.spring_j).epsilon(0.02));
    CHECK(e.spring_j / e.output_j > 0.01);
    CHECK(e.spring_j / e.motor_j > 0.004);
    CHECK(std::abs(e.BalanceError()) < 0.002);  // 0.03 % at mu 0, 0.01 % at mu 30
  }
}

TEST_CASE("The gear train: losses driving, fed back or self-locking in a descent",
          "[dynamics][gears]") {
  // A vertical climb and a vertical descent of the paper's bore: in the climb the outputs take
  // power all the way (motor work = output work / eta_forward), in the descent the load drives
  // them (output work < 0): through the default self-locking worm (eta_back = -0.14) the motor
  // still works, 0.14 of the load's power, to let it down; with a back-drivable train
  // (eta_back = 0.6) it gets 0.6 of it back.
  auto pipe = [](const char* dir) {
    return Route(network::ReadNetwork(
        std::string(R"({"format": "pipeclimb-network/1", "pipe": {"id_mm": 276},
            "start": {"point_mm": [0, 0, 0], "direction": ")") +
            dir + R"("}, "route": [{"type": "pipe", "length_mm": 1500}]})",
        "pipe.json"));
  };
  const robot::Robot& r = robot::DefaultRobot();
  CHECK(r.gear_efficiency_forward == 0.43);
  CHECK(r.gear_efficiency_back == -0.14);
  {
    const Route up = pipe("+z");
    const Energy e = Run(up, r, 0, Layout::k3ood).summary.energy;
    CHECK(e.output_j > 0);
    CHECK(e.motor_j == Approx(e.output_j / 0.43).epsilon(1e-9));
    CHECK(e.motor_fed_back_j == 0);
    CHECK(e.gear_loss_j == Approx(e.output_j * (1 / 0.43 - 1)).epsilon(1e-9));
    // The outputs' work is the climb, the rolling and the slip (independent of the gears).
    CHECK(e.output_j ==
          Approx(e.potential_j + e.kinetic_j + e.slip_j + e.rolling_j + e.spring_j).epsilon(0.005));
    CHECK(e.potential_j == Approx(r.mass_kg * 9.80665 * 1.3).epsilon(0.01));  // 1500 - L_R
  }
  const Route down = pipe("-z");
  const Energy locked = Run(down, r, 0, Layout::k3ood).summary.energy;
  CHECK(locked.output_j < 0);
  CHECK(locked.motor_fed_back_j == 0);
  CHECK(locked.motor_j == Approx(0.14 * -locked.output_j).epsilon(1e-9));
  CHECK(locked.motor_j > 0);  // self-locking: the motor works on the way down
  const Energy free =
      Run(down, With(R"("drive": {"gear_efficiency_back": 0.6})"), 0, Layout::k3ood).summary.energy;
  CHECK(free.motor_driving_j == 0);
  CHECK(free.motor_fed_back_j == Approx(0.6 * -free.output_j).epsilon(1e-9));
  CHECK(std::abs(free.BalanceError()) < 0.005);
}

TEST_CASE("The friction law converges as its creep speed shrinks", "[dynamics][creep]") {
  // F = mu N tanh(slip / v_c) tends to Coulomb's law as v_c -> 0. A drive whose outputs can follow
  // the ground (3-OOD, cascade) then sticks: its slip loss and the tracks' lead fall in
  // proportion to v_c, and its traverse time tends to the kinematic one. A drive that cannot
  // (locked) slips by kinematics: its loss tends to a finite value (58.6 J at mu 30 on the paper
  // network) and its lead to about 60 mm. Measured at v_c 8, 4, 2, 1, 0.5, 0.25 mm/s: 3-OOD slip
  // 2.11, 1.03, 0.51, 0.25, 0.13, 0.063 J; locked 54.6, 59.0, 59.0, 58.7, 58.6, 58.6 J.
  Route route = Paper();
  auto run = [&](double vc, Layout layout) {
    return Run(route, With(R"("traction": {"creep_speed_mm_s": )" + std::to_string(vc) + "}"), 30,
               layout)
        .summary;
  };
  const SimSummary a = run(1.0, Layout::k3ood), b = run(0.5, Layout::k3ood);
  CHECK(b.energy.slip_j == Approx(0.5 * a.energy.slip_j).epsilon(0.03));
  CHECK(b.lost_mm == Approx(0.5 * a.lost_mm).epsilon(0.03));
  CHECK(b.traverse_time_s == Approx(b.kinematic_time_s).epsilon(0.001));
  const SimSummary la = run(1.0, Layout::kLocked), lb = run(0.5, Layout::kLocked);
  CHECK(lb.energy.slip_j == Approx(la.energy.slip_j).epsilon(0.005));  // converged
  CHECK(lb.energy.slip_j > 50);
}
