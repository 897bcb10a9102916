#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/envelope.h"
#include "kinematics/paths.h"
#include "support/test_networks.h"

using namespace pipeclimb;
using namespace pipeclimb::analysis;
using network::Route;
using network::Vec3;

namespace {

Route Paper() { return Route(network::LoadNetwork(pipeclimb::testing::SourcePath("networks/mpc3-paper.json"))); }

// Independent exact wall distance in a torus: bisection on the tube's implicit function.
double ExactTorusRay(const network::Segment& arc, const Vec3& a, const Vec3& u) {
  auto inside = [&](double lam) {
    Vec3 v = a + lam * u - arc.center;
    Vec3 inplane = v - v.dot(arc.binormal) * arc.binormal;
    double rho = inplane.norm() - arc.radius;
    return rho * rho + std::pow(v.dot(arc.binormal), 2) < arc.r0 * arc.r0;
  };
  double lo = 0, hi = 2 * arc.r0;
  REQUIRE(inside(lo));
  REQUIRE_FALSE(inside(hi));
  for (int i = 0; i < 200; ++i) {
    double mid = 0.5 * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

TEST_CASE("The module QP: full contact, one roller, no contact, tilt", "[analysis]") {
  const robot::Robot& r = robot::DefaultRobot();
  // Straight pipe of the paper: every roller 138 mm out: preload 1.25 mm, three contacts.
  ModuleState m = SolveModule(r, std::vector<double>{138, 138, 138});
  CHECK(m.c_front == Approx(1.25).margin(1e-12));
  CHECK(m.c_rear == Approx(1.25).margin(1e-12));
  CHECK(m.contacts == 3);
  CHECK(m.normal_n == Approx(2 * 15 * 1.25));
  // Only the middle roller near the wall (an intrados): the bar stays parallel, one contact.
  m = SolveModule(r, std::vector<double>{145, 137, 145});
  CHECK(m.c_front == Approx(2.25));
  CHECK(m.c_rear == Approx(2.25));
  CHECK(m.contacts == 1);
  CHECK(m.tilt_deg == Approx(0).margin(1e-12));
  // Beyond reach: fully extended, no contact, the gap reported.
  m = SolveModule(r, std::vector<double>{150, 141, 150});
  CHECK(m.contacts == 0);
  CHECK(m.normal_n == 0);
  CHECK(m.gap_mm == Approx(141 - 139.25));
  // Front roller pushed in by 6 mm more than the rear: the bar tilts through both end rollers.
  m = SolveModule(r, std::vector<double>{138, 200, 132});
  // c(x) linear through linkages at -50 and +50: c(-75) = 1.25 and c(75) = 7.25.
  double slope = (7.25 - 1.25) / 150;
  CHECK(m.c_front == Approx(1.25 + slope * 125).margin(1e-9));
  CHECK(m.c_rear == Approx(1.25 + slope * 25).margin(1e-9));
  CHECK(m.contacts == 2);
  CHECK(m.tilt_deg == Approx(std::atan(slope) * 180 / M_PI));
  // Over an opening every ray escapes.
  const double inf = std::numeric_limits<double>::infinity();
  m = SolveModule(r, std::vector<double>{inf, inf, inf});
  CHECK(m.contacts == 0);
  CHECK(std::isinf(m.gap_mm));
}

TEST_CASE("Paper network: 1.25 mm preload in the vertical straight, the sag in the horizontal", "[analysis]") {
  Route route = Paper();
  const robot::Robot& r = robot::DefaultRobot();
  WallModel wall(route, nullptr, WallMode::kAuto);
  PoseSolver solver(route, r, wall);
  for (double mu : {0.0, 17.0, 30.0, 60.0}) {
    PoseState p = solver.Solve(300, mu);  // vertical riser
    CHECK(p.balanced);
    for (const auto& m : p.modules) {
      CHECK(m.c_front == Approx(1.25).margin(0.01));
      CHECK(m.c_rear == Approx(1.25).margin(0.01));
      CHECK(m.contacts == 3);
    }
    // Horizontal run (route[2], s 1208..1558): three linear springs at 120 degrees carry the
    // weight with stiffness 1.5 K, K = 2 k per module: sag = m g / (1.5 K).
    PoseState h = solver.Solve(1383, mu);
    CHECK(h.balanced);
    network::Pose pose = route.At(1383);
    Vec3 delta = h.delta_e1 * pose.f.e1 + h.delta_e2 * pose.f.e2;
    const double closed = r.mass_kg * kGravity / (1.5 * 2 * r.spring_rate_n_per_mm);
    INFO("mu " << mu << " sag " << delta.norm() << " closed form " << closed);
    CHECK(delta.norm() == Approx(closed).epsilon(0.01));
    CHECK(delta.normalized().z() == Approx(-1).margin(1e-6));  // straight down
  }
}

TEST_CASE("Bend compressions match exact torus geometry for the body offset", "[analysis]") {
  Route route = Paper();
  const robot::Robot& r = robot::DefaultRobot();
  WallModel wall(route, nullptr, WallMode::kAuto);
  PoseSolver solver(route, r, wall);
  for (double s : {879.0, 2216.0}) {  // the middles of the elbow and of the return
    const network::Pose pose = route.At(s);
    const network::Segment& arc = route.segments()[pose.segment];
    REQUIRE(arc.kind == network::Segment::Kind::kArc);
    for (double mu : {0.0, 30.0, 60.0}) {
      PoseState p = solver.Solve(s, mu);
      REQUIRE(p.balanced);
      auto u = kinematics::ModuleDirections(pose.f, mu);
      const Vec3 axis = pose.p + p.delta_e1 * pose.f.e1 + p.delta_e2 * pose.f.e2;
      for (int i = 0; i < 3; ++i) {
        const ModuleState& m = p.modules[i];
        for (size_t k = 0; k < r.roller_offsets_mm.size(); ++k) {
          const double x = r.roller_offsets_mm[k];
          const double d = ExactTorusRay(arc, axis + x * pose.f.t, u[i]);
          const double c_wall = r.free_radius_mm - d;  // compression that puts the roller on the wall
          INFO("s " << s << " mu " << mu << " module " << i << " roller " << x);
          CHECK(m.wall_mm[k] == Approx(d).margin(1e-6));
          CHECK(m.roller_c[k] >= c_wall - 1e-6);  // never through the wall
          if (k == 0 || k + 1 == r.roller_offsets_mm.size()) {
            // At the module ends: on the wall if in contact, else standing off it.
            if (m.roller_c[k] - c_wall < 1e-6) CHECK(m.roller_c[k] == Approx(c_wall).margin(0.05));
          }
        }
      }
    }
  }
}

TEST_CASE("Analytic and mesh wall distances agree within the tessellation tolerance", "[analysis]") {
  Route route = Paper();
  const double tol = 0.2;
  geometry::Bore bore(route, {tol});
  WallModel analytic(route, nullptr, WallMode::kAuto);
  WallModel mesh(route, &bore, WallMode::kMesh);
  int n = 0;
  for (double s = 80; s < route.length() - 80; s += 37.1) {  // rollers stay on the route
    network::Pose pose = route.At(s);
    for (double x : {-75.0, 0.0, 75.0})
      for (int k = 0; k < 7; ++k) {
        double a = 2 * M_PI * k / 7 + 0.3;
        Vec3 dir = std::cos(a) * pose.f.e1 + std::sin(a) * pose.f.e2;
        Vec3 from = pose.p + 1.5 * pose.f.e1 + x * pose.f.t;  // off the centre line, like a body offset
        double da = analytic.Ray(from, dir, s + x), dm = mesh.Ray(from, dir, s + x);
        INFO("s " << s << " x " << x << " angle " << a);
        CHECK(std::abs(da - dm) <= tol);
        ++n;
        Vec3 q = from + 0.5 * da * dir;
        CHECK(std::abs(analytic.Clearance(q, s + x) - mesh.Clearance(q, s + x)) <= tol);
      }
  }
  CHECK(n > 1000);
}

TEST_CASE("Cascade climbing capacity is two thirds of the 3-OOD's for equal normal forces", "[analysis]") {
  PoseState p;
  for (auto& m : p.modules) m.normal_n = 40;
  TractionCapacity c = Capacity(robot::DefaultRobot(), p);
  CHECK(c.cascade == Approx(2.0 / 3.0 * c.ood3));
  CHECK(c.locked == Approx(c.ood3));
  p.modules[1].normal_n = 0;  // an open differential passes no torque when one output spins
  CHECK(Capacity(robot::DefaultRobot(), p).ood3 == 0);
}
