#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "kinematics/paths.h"
#include "pcf/pcf.h"
#include "support/test_networks.h"
#include "verdicts/verdicts.h"

using namespace pipeclimb;
using namespace pipeclimb::mechanics;
using namespace pipeclimb::verdicts;
using network::Route;
using network::Vec3;

namespace {
bool IsEccentric(const network::Fitting& f) {
  const network::Reducer* r = f.get<network::Reducer>();
  return r && r->eccentric;
}

Route Paper() {
  return Route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/mpc3-paper.json")));
}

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

TEST_CASE("Paper network: 1.25 mm preload in the vertical straight, the sag in the horizontal",
          "[analysis]") {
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
    const double closed = r.mass_kg * units::kGravity / (1.5 * 2 * r.spring_rate_n_per_mm);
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
          const double c_wall =
              r.free_radius_mm - d;  // compression that puts the roller on the wall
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

TEST_CASE("Analytic and mesh wall distances agree within the tessellation tolerance",
          "[analysis]") {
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
        Vec3 from =
            pose.p + 1.5 * pose.f.e1 + x * pose.f.t;  // off the centre line, like a body offset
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

TEST_CASE("Cascade climbing capacity is two thirds of the 3-OOD's for equal normal forces",
          "[analysis]") {
  PoseState p;
  for (auto& m : p.modules) m.normal_n = 40;
  TractionCapacity c = Capacity(robot::DefaultRobot(), p);
  CHECK(c.cascade == Approx(2.0 / 3.0 * c.ood3));
  CHECK(c.locked == Approx(c.ood3));
  p.modules[1].normal_n = 0;  // an open differential passes no torque when one output spins
  CHECK(Capacity(robot::DefaultRobot(), p).ood3 == 0);
}

TEST_CASE("Analytic reducers, run tees and caps agree with the mesh", "[analysis][wall]") {
  // NPS 10 -> 8 concentric, 8 -> 10 eccentric (flat down, and with the PCF-style offset), an
  // equal tee and a reducing tee followed on their runs.
  Route route = pipeclimb::testing::BuildRoute(pipeclimb::testing::NetworkJson(R"([
    {"type": "pipe", "length_mm": 600},
    {"type": "reducer", "kind": "concentric", "to": {"nps": "8", "schedule": "40"}},
    {"type": "pipe", "length_mm": 500},
    {"type": "reducer", "kind": "eccentric", "to": {"nps": "10", "schedule": "40"}, "flat": "-x"},
    {"type": "pipe", "length_mm": 500},
    {"type": "tee", "branch_toward": "+y"},
    {"type": "pipe", "length_mm": 500},
    {"type": "tee", "branch_toward": [1, 1, 0], "branch": {"nps": "4", "schedule": "40"}},
    {"type": "pipe", "length_mm": 400},
    {"type": "reducer", "kind": "eccentric", "to": {"nps": "8", "schedule": "40"}, "flat": "+y", "offset_mm": 27},
    {"type": "pipe", "length_mm": 600},
    {"type": "cap"}])"));
  const double tol = 0.2;
  geometry::Bore bore(route, {tol});
  WallModel analytic(route, nullptr, WallMode::kAuto);
  WallModel mesh(route, &bore, WallMode::kMesh);
  int n = 0, near_rim = 0, bad = 0, clear_checked = 0;
  double worst = 0;
  for (double s = 100; s < route.length() - 40; s += 13.7) {
    network::Pose pose = route.At(s);
    const int fi = route.segments()[route.SegmentAt(s)].fitting;
    const auto& f = route.network().fittings[fi];
    for (int k = 0; k < 24; ++k) {
      double a = 2 * M_PI * k / 24 + 0.1;
      for (double tilt : {0.0, 0.35}) {
        Vec3 dir =
            (std::cos(a) * pose.f.e1 + std::sin(a) * pose.f.e2 + tilt * pose.f.t).normalized();
        Vec3 from = pose.p + 2.0 * pose.f.e2;
        double da = analytic.Ray(from, dir, s), dm = mesh.Ray(from, dir, s);
        ++n;
        // The mesh's chords are within tol of the wall along its normal; along an oblique ray the
        // gap grows as 1 / cos(incidence). The wall normal at the hit: radial from the branch axis
        // on a branch's wall, else from the pipe axis. Rays that graze the rim of a branch
        // opening may pass between the mesh's chords: counted apart.
        Vec3 normal = Vec3::Zero();
        bool rim = false, head = false;
        if (std::isfinite(da)) {
          const Vec3 hit = from + da * dir;
          for (const auto& g : route.fittings()) {
            const auto& tf = route.network().fittings[g.index];
            const network::Tee* tee = tf.get<network::Tee>();
            if (!tee) continue;
            const Vec3 v = hit - g.tee_center;
            const double along = v.dot(g.branch_dir);
            const Vec3 radial = v - along * g.branch_dir;
            const double r_run = route.joints()[g.index].bore_radius;
            if (along > 0 && std::abs(radial.norm() - tee->branch.bore_radius_mm()) < 0.5 &&
                along > 0.5 * r_run)
              normal = radial.normalized();
            const double run_h = v.dot(g.run_dir);
            if (std::abs(radial.norm() - tee->branch.bore_radius_mm()) < 3 &&
                std::abs(along - std::sqrt(std::max(0.0, r_run * r_run - run_h * run_h))) < 3)
              rim = true;
          }
          const auto& cap = route.fittings().back();
          const double rc = route.joints()[cap.index].bore_radius, Ac = 0.5 * rc;
          const network::Joint& cj = route.joints()[cap.index];
          const Vec3 head0 = cj.p + (route.network().fittings[cap.index].run_mm() - Ac) * cj.f.t;
          const Vec3 vh = hit - head0;
          const double hz = vh.dot(cj.f.t);
          if (hz > 0 && normal.isZero()) {
            normal = (hz / (Ac * Ac) * cj.f.t + (vh - hz * cj.f.t) / (rc * rc)).normalized();
            head = true;
          }
          if (normal.isZero()) {
            network::Pose hp = route.At(s);
            Vec3 v = hit - hp.p;
            normal = (v - v.dot(hp.f.t) * hp.f.t).normalized();
          }
        }
        // On the cap's head two tessellations add up: the rings' chords and the profile's.
        const double allowed = (head ? 1.5 : 1.0) * tol / std::max(std::abs(normal.dot(dir)), 0.05);
        if (std::isfinite(da) != std::isfinite(dm) ||
            (std::isfinite(da) && std::abs(da - dm) > allowed)) {
          if (rim)
            ++near_rim;
          else {
            ++bad;
            worst = std::max(worst, std::abs(da - dm) / allowed);
            WARN("ray s " << s << " fitting " << fi << " angle " << a << " tilt " << tilt
                          << ": analytic " << da << " mesh " << dm << " allowed " << allowed);
          }
        }
        if (!std::isfinite(da)) continue;
        Vec3 q = from + 0.5 * da * dir;
        const double ca = analytic.Clearance(q, s), cm = mesh.Clearance(q, s);
        INFO("clearance at s " << s << " fitting " << fi << " (" << network::ToString(f.type())
                               << ") angle " << a << " tilt " << tilt);
        CHECK(ca <= cm + tol);  // never more clearance than there is
        // Equal where the walls are exact (no eccentric reducer or cap head within reach, where
        // the model takes a lower bound).
        bool ecc_near = false;
        for (const auto& g : route.fittings())
          if ((IsEccentric(route.network().fittings[g.index]) ||
               route.network().fittings[g.index].type() == network::FittingType::kCap) &&
              s > g.s0 - 2 * route.joints()[g.index].bore_radius &&
              s < g.s1 + 2 * route.joints()[g.index].bore_radius)
            ecc_near = true;
        if (!ecc_near && (f.type() == network::FittingType::kPipe ||
                          (f.type() == network::FittingType::kReducer && !IsEccentric(f)))) {
          CHECK(std::abs(ca - cm) <= tol);
          ++clear_checked;
        }
      }
    }
  }
  CHECK(bad == 0);
  CHECK(worst <= 1.0);
  CHECK(near_rim < n / 100);
  CHECK(n > 5000);
  CHECK(clear_checked > 1000);
}

namespace {
// Independent of WallModel: a point is inside the paper network's bore when it is within the bore
// radius of some segment's centre line (a line piece or an arc; the paper network has one bore).
bool InsideRoute(const Route& route, const Vec3& p) {
  for (const network::Segment& sg : route.segments()) {
    if (sg.kind == network::Segment::Kind::kLine) {
      const double h = std::clamp((p - sg.p0).dot(sg.dir), 0.0, sg.length);
      if ((p - (sg.p0 + h * sg.dir)).norm() < sg.r0) return true;
    } else {
      const Vec3 v = p - sg.center;
      const double z = v.dot(sg.binormal);
      const Vec3 inplane = v - z * sg.binormal;
      // Angle from the start radius (centre -> start point) within the arc's sweep.
      const Vec3 r0 = -sg.normal0, r90 = sg.binormal.cross(r0);
      double ang = std::atan2(inplane.dot(r90), inplane.dot(r0));
      if (ang < -1e-12 || ang > sg.angle_rad + 1e-12) continue;
      const double rho = inplane.norm() - sg.radius;
      if (rho * rho + z * z < sg.r0 * sg.r0) return true;
    }
  }
  return false;
}
double IndependentRay(const Route& route, const Vec3& a, const Vec3& u) {
  double lo = 0, hi = 400;
  REQUIRE(InsideRoute(route, a));
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (InsideRoute(route, a + mid * u) ? lo : hi) = mid;
  }
  return lo;
}
}  // namespace

TEST_CASE("Analytic tees followed into their branch agree with the mesh", "[analysis][wall]") {
  // An equal tee and a reducing tee (NPS 10 -> 6), each followed into its branch: the run goes on
  // past the centre to its dead end (an opening), the route turns up the branch stub.
  Route route = pipeclimb::testing::BuildRoute(pipeclimb::testing::NetworkJson(R"([
    {"type": "pipe", "length_mm": 600},
    {"type": "tee", "branch_toward": "+y", "follow": "branch"},
    {"type": "pipe", "length_mm": 600},
    {"type": "tee", "branch_toward": [1, 0, 1], "follow": "branch",
     "branch": {"nps": "6", "schedule": "40"}},
    {"type": "pipe", "length_mm": 500}])"));
  const double tol = 0.2;
  geometry::Bore bore(route, {tol});
  WallModel analytic(route, nullptr, WallMode::kAuto);
  WallModel mesh(route, &bore, WallMode::kMesh);
  int n = 0, near_rim = 0, bad = 0, openings = 0, into_branch = 0, clear_checked = 0;
  double worst = 0;
  for (double s = 100; s < route.length() - 100; s += 11.3) {
    network::Pose pose = route.At(s);
    for (int k = 0; k < 24; ++k) {
      const double a = 2 * M_PI * k / 24 + 0.1;
      for (double tilt : {0.0, 0.35, -0.35}) {
        const Vec3 dir =
            (std::cos(a) * pose.f.e1 + std::sin(a) * pose.f.e2 + tilt * pose.f.t).normalized();
        const Vec3 from = pose.p + 2.0 * pose.f.e2;
        const double da = analytic.Ray(from, dir, s), dm = mesh.Ray(from, dir, s);
        // The mesh's ray query looks at the fittings next to s only: rays that go further (up
        // a branch and on) are not compared. A module reaches less than 200 mm.
        if (std::min(da, dm) > 400) {
          if (!std::isfinite(da)) ++openings;
          continue;
        }
        ++n;
        // The wall normal at the hit, from the axis of the tube it lies on; near the rim of a
        // branch opening the mesh's chords and the exact intersection curve differ: apart.
        Vec3 normal = Vec3::Zero();
        bool rim = false;
        if (std::isfinite(da)) {
          const Vec3 hit = from + da * dir;
          for (const auto& g : route.fittings()) {
            const network::Tee* tee = route.network().fittings[g.index].get<network::Tee>();
            if (!tee) continue;
            const Vec3 v = hit - g.tee_center;
            const double along = v.dot(g.branch_dir), run_h = v.dot(g.run_dir);
            const Vec3 rb = v - along * g.branch_dir, rr = v - run_h * g.run_dir;
            const double r_run = route.joints()[g.index].bore_radius;
            const double r_b = tee->branch.bore_radius_mm();
            if (std::abs(rb.norm() - r_b) < 0.5 && along > 0) normal = rb.normalized();
            // (The pipe before a tee is coaxial with its run, the pipe after with its branch.)
            if (std::abs(rr.norm() - r_run) < 0.5 && run_h <= tee->center_to_end_mm &&
                (along < 0.5 * r_run || std::abs(rb.norm() - r_b) > 0.5))
              normal = rr.normalized();
            if (std::abs(rb.norm() - r_b) < 3 && std::abs(rr.norm() - r_run) < 3) rim = true;
          }
          if (normal.isZero()) {
            network::Pose hp = route.At(std::clamp(s, 0.0, route.length()));
            const Vec3 v = hit - hp.p;
            normal = (v - v.dot(hp.f.t) * hp.f.t).normalized();
          }
          for (const auto& g : route.fittings())
            if (route.network().fittings[g.index].IntoBranch() &&
                (hit - g.tee_center).dot(g.branch_dir) > route.joints()[g.index].bore_radius)
              ++into_branch;
        }
        const double allowed = tol / std::max(std::abs(normal.dot(dir)), 0.05);
        if (std::isfinite(da) != std::isfinite(dm) ||
            (std::isfinite(da) && std::abs(da - dm) > allowed)) {
          if (rim) {
            ++near_rim;
          } else {
            ++bad;
            worst = std::max(
                worst, std::isfinite(da) && std::isfinite(dm) ? std::abs(da - dm) / allowed : 1e9);
            WARN("ray s " << s << " angle " << a << " tilt " << tilt << ": analytic " << da
                          << " mesh " << dm << " allowed " << allowed);
          }
        }
        // Clearance is asked near s: points half-way along the rays that stay there.
        if (!std::isfinite(da) || da > 250) continue;
        const Vec3 q = from + 0.5 * da * dir;
        const double ca = analytic.Clearance(q, s), cm = mesh.Clearance(q, s);
        INFO("clearance at s " << s << " angle " << a << " tilt " << tilt);
        CHECK(ca <= cm + tol);  // never more clearance than there is
        CHECK(ca > -tol);       // the point is inside
        ++clear_checked;
      }
    }
  }
  CHECK(bad == 0);
  CHECK(worst <= 1.0);
  CHECK(near_rim < n / 50);
  CHECK(n > 10000);
  CHECK(openings > 50);      // out through a run's dead end
  CHECK(into_branch > 200);  // walls met up a branch
  CHECK(clear_checked > 5000);
}

TEST_CASE("A linkage on its extension stop: the wall gets the spring force less the stop's",
          "[analysis]") {
  // Only the rear roller (x = -75) meets a wall 138 mm out; the others face openings. By hand:
  // minimise k/2 (c_f^2 + c_r^2) with c(-75) = 1.25 c_r - 0.25 c_f >= 1.25 and c >= 0: the front
  // linkage goes to its stop (c_f = 0), c_r = 1, the roller's multiplier N = k c_r / 1.25 = 12 N
  // and the stop's sigma = 0.25 N = 3 N: of the springs' 15 N, 12 N reach the wall.
  const robot::Robot& r = robot::DefaultRobot();
  const double inf = std::numeric_limits<double>::infinity();
  const ModuleState m = SolveModule(r, std::vector<double>{138, inf, inf});
  CHECK(m.c_front == Approx(0).margin(1e-12));
  CHECK(m.c_rear == Approx(1.0).margin(1e-12));
  CHECK(m.roller_n[0] == Approx(12.0).margin(1e-9));
  CHECK(m.stop_front_n == Approx(3.0).margin(1e-9));
  CHECK(m.stop_rear_n == 0);
  CHECK(m.normal_n == Approx(12.0).margin(1e-9));
  CHECK(m.LinkFront(r.spring_rate_n_per_mm) + m.LinkRear(r.spring_rate_n_per_mm) ==
        Approx(m.normal_n));
  // Three rollers on one wall: the least-norm split, 2 k c / 3 each.
  const ModuleState s = SolveModule(r, std::vector<double>{138, 138, 138});
  for (int k = 0; k < 3; ++k) CHECK(s.roller_n[k] == Approx(2 * 15 * 1.25 / 3));
}

TEST_CASE("Vertical riser: symmetric, untilted, 1.25 mm preload on every linkage", "[analysis]") {
  Route route = Paper();
  WallModel wall(route, nullptr, WallMode::kAuto);
  PoseSolver solver(route, robot::DefaultRobot(), wall);
  for (double mu : {0.0, 40.0, 90.0}) {
    const PoseState p = solver.Solve(300, mu);
    REQUIRE(p.balanced);
    CHECK(std::abs(p.delta_e1) < 1e-6);
    CHECK(std::abs(p.delta_e2) < 1e-6);
    CHECK(p.TiltDeg() < 1e-6);
    for (const auto& m : p.modules) {
      CHECK(m.c_front == Approx(1.25).margin(1e-6));
      CHECK(m.normal_n == Approx(2 * 15 * 1.25).margin(1e-5));
    }
  }
}

TEST_CASE("Every pose along the paper network is in balance, recomputed from the pose alone",
          "[analysis]") {
  // From the reported pose only (body centre and frame, module directions, compressions, roller
  // forces, stops), with wall distances from an independent inside test: each roller is never
  // through the wall and touches it where it carries force (complementarity); each bar balances
  // its springs, stops and roller forces; the body balances gravity and the roller forces, in
  // force and moment, to 1e-6 N and N mm.
  Route route = Paper();
  const robot::Robot& r = robot::DefaultRobot();
  WallModel wall(route, nullptr, WallMode::kAuto);
  PoseSolver solver(route, r, wall);
  const double k = r.spring_rate_n_per_mm;
  const double xr = r.linkage_offsets_mm[0], xf = r.linkage_offsets_mm[1];
  int poses = 0;
  for (double mu : {0.0, 30.0, 60.0, 100.0}) {
    ForEachPose(solver, Stations(route, r, 23.0), mu, [&](const PoseState& p) {
      REQUIRE(p.balanced);
      ++poses;
      const Vec3 a = p.body_W.t;
      Vec3 F = r.mass_kg * Vec3(0, 0, -units::kGravity), M = Vec3::Zero();
      for (int i = 0; i < 3; ++i) {
        const ModuleState& m = p.modules[i];
        double n = 0, nx = 0;
        for (size_t j = 0; j < r.roller_offsets_mm.size(); ++j) {
          const double x = r.roller_offsets_mm[j];
          const double d = IndependentRay(route, p.center_W + x * a, p.u_W[i]);
          const double c = m.c_rear + (m.c_front - m.c_rear) * (x - xr) / (xf - xr);
          INFO("s " << p.s << " mu " << mu << " module " << i << " roller " << j);
          CHECK(c >= r.free_radius_mm - d - 1e-6);  // not through the wall
          if (m.roller_n[j] > 1e-9) CHECK(c == Approx(r.free_radius_mm - d).margin(1e-6));
          CHECK(m.roller_n[j] >= 0);
          n += m.roller_n[j];
          nx += m.roller_n[j] * x;
        }
        REQUIRE(m.rims == 0);  // no openings on this network
        // The bar: springs out, stops and wall in; forces and moments about the body centre.
        CHECK(k * (m.c_front + m.c_rear) - m.stop_front_n - m.stop_rear_n ==
              Approx(n).margin(1e-7));
        CHECK((k * m.c_front - m.stop_front_n) * xf + (k * m.c_rear - m.stop_rear_n) * xr ==
              Approx(nx).margin(1e-6));
        F -= n * p.u_W[i];
        M -= nx * a.cross(p.u_W[i]);
      }
      CHECK(std::abs(F.dot(p.body_W.e1)) <= 1e-6);
      CHECK(std::abs(F.dot(p.body_W.e2)) <= 1e-6);
      CHECK(std::abs(M.dot(p.body_W.e1)) <= 1e-6);
      CHECK(std::abs(M.dot(p.body_W.e2)) <= 1e-6);
    });
  }
  CHECK(poses > 300);
}
