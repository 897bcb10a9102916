// The independent multibody engine (docs/model.md §9) against closed forms, the reduced model and
// itself (convergence). Heavy (a paper traverse is ~15-30 s): its own executable, label "heavy".
#include "multibody/multibody.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/units.h"
#include "dynamics/simulate.h"
#include "geometry/bore.h"
#include "kinematics/paths.h"
#include "mechanics/wall.h"
#include "pcf/pcf.h"
#include "support/test_networks.h"

using namespace pipeclimb;
using dynamics::Layout;
using dynamics::SimResult;
using network::Route;

namespace {

Route Paper() {
  return Route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/mpc3-paper.json")));
}

Route Riser(double length_mm) {
  return pipeclimb::testing::BuildRoute(pipeclimb::testing::NetworkJson(
      R"([{"type": "pipe", "length_mm": )" + std::to_string(length_mm) + "}]",
      R"({"id_mm": 276})"));
}

SimResult Multibody(const Route& route, const robot::Robot& robot, double mu,
                    const multibody::EngineOptions& eng = {}, Layout layout = Layout::k3ood) {
  geometry::Bore bore(route, geometry::MeshOptions{eng.mesh_tolerance_mm});
  dynamics::SimOptions o;
  o.layout = layout;
  o.record = false;
  return multibody::Simulate(route, robot, bore.RouteMesh(), mu, o, eng);
}

SimResult Reduced(const Route& route, const robot::Robot& robot, double mu,
                  Layout layout = Layout::k3ood) {
  mechanics::WallModel wall(route, nullptr, mechanics::WallMode::kAuto);
  dynamics::SimOptions o;
  o.layout = layout;
  o.record = false;
  return dynamics::Simulate(route, robot, wall, mu, o);
}

robot::Robot With(const std::string& json) {
  return robot::ReadRobot(R"({"format": "pipeclimb-robot/1", )" + json + "}", "t.json");
}

// Catch2 2 has no SKIP: say so and pass (setup.sh installs the engine; CI builds and runs it).
void NotBuilt() { WARN("built without the multibody engine (libbullet-dev): skipped"); }

double RelDiff(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST_CASE("Multibody: a vertical climb does the closed form's work at the 3-OOD's speed",
          "[multibody]") {
  if (!multibody::Available()) return NotBuilt();
  const robot::Robot& r = robot::DefaultRobot();
  Route riser = Riser(500);
  SimResult mb = Multibody(riser, r, 0);
  REQUIRE(mb.summary.completed);
  // No slip in a straight: the no-slip 3-OOD time.
  CHECK(mb.summary.traverse_time_s == Approx(mb.summary.kinematic_time_s).epsilon(0.005));
  // The outputs lift the weight and overcome rolling resistance under the preload's normal force
  // (three modules, two linkages each at the 1.25 mm preload): work = (m g + c_rr N) d.
  const double c0 = r.free_radius_mm - 138.0;
  const double N = 3 * 2 * r.spring_rate_n_per_mm * c0;
  const double work = (r.mass_kg * units::kGravity + r.rolling_resistance_coefficient * N) * 1e-3 *
                      mb.summary.distance_mm;
  INFO("multibody output " << mb.summary.energy.output_j << " J, closed form " << work << " J");
  CHECK(mb.summary.energy.output_j == Approx(work).epsilon(0.02));
  // The energy balance from the engine's own contact forces and slip velocities closes.
  CHECK(std::abs(mb.summary.energy.BalanceError()) < 0.01);
  // And the reduced model does the same work, less its creep slip (the regularised Coulomb law
  // slips in proportion to its creep speed, docs/model.md §5; the engine's Coulomb law sticks).
  SimResult red = Reduced(riser, r, 0);
  CHECK(mb.summary.energy.slip_j < 1e-3);
  CHECK(RelDiff(mb.summary.energy.output_j,
                red.summary.energy.output_j - red.summary.energy.slip_j) < 0.005);
}

TEST_CASE("Multibody: halving the step or doubling the contact stiffness changes the bends < 1 %",
          "[multibody]") {
  if (!multibody::Available()) return NotBuilt();
  // The figures compared with the reduced model (no friction across the tracks, next tests) at
  // mu 30, the orientation with three different track speeds.
  Route route = Paper();
  multibody::EngineOptions base;
  base.lateral_friction = false;
  multibody::EngineOptions half = base, stiff = base;
  half.step_s = 0.5 * base.step_s;
  stiff.contact_stiffness_n_m = 2 * base.contact_stiffness_n_m;
  SimResult a = Multibody(route, robot::DefaultRobot(), 30, base);
  REQUIRE(a.summary.completed);
  for (const auto& eng : {half, stiff}) {
    SimResult b = Multibody(route, robot::DefaultRobot(), 30, eng);
    REQUIRE(b.summary.completed);
    CHECK(RelDiff(b.summary.traverse_time_s, a.summary.traverse_time_s) < 0.01);
    for (size_t k = 0; k < 2; ++k)
      for (int i = 0; i < 3; ++i) {
        INFO("step " << eng.step_s << " s, stiffness " << eng.contact_stiffness_n_m << ", bend "
                     << k << ", track " << i);
        CHECK(RelDiff(b.summary.bends[k].mean_u_mm_s[i], a.summary.bends[k].mean_u_mm_s[i]) < 0.01);
        CHECK(RelDiff(b.summary.bends[k].mid_compression_mm[i],
                      a.summary.bends[k].mid_compression_mm[i]) < 0.01);
      }
  }
}

TEST_CASE("Multibody: friction across the tracks wedges the robot in the elbow at mu 0",
          "[multibody]") {
  if (!multibody::Available()) return NotBuilt();
  Route route = Paper();
  SimResult on = Multibody(route, robot::DefaultRobot(), 0);
  // The reduced model (no friction across the tracks in its poses) gets through.
  CHECK(Reduced(route, robot::DefaultRobot(), 0).summary.completed);
  // The multibody robot, its bars fixed across, stalls where its front enters the elbow
  // (route[1] begins at s = 550 mm): the body cannot turn into the bend without sliding its
  // rollers sideways, and the inner track's low normal force limits the 3-OOD's push.
  CHECK(on.summary.stalled);
  CHECK(on.summary.stop_s_mm > 450);
  CHECK(on.summary.stop_s_mm < 650);
  // Let the rollers roll freely across (omni rollers) and the same robot passes (next test).
}

TEST_CASE("Multibody: with no friction across the tracks both engines agree at mu 0, 30, 60",
          "[multibody]") {
  if (!multibody::Available()) return NotBuilt();
  // The reduced model's poses have no force across the tracks. Give the engine's rollers a free
  // roll across (omni rollers, --mb-lateral-friction off) and it makes the same assumption: then
  // the two agree in both bends at every orientation the paper uses, within 2 % for the track
  // speeds and 0.5 mm for the mid-bend compressions (issue 16's limits). With the friction across
  // on (the default) the robot wedges at mu 0 (test above) and module B's mid-elbow compression
  // at mu 60 is 2.3 mm off (checked below): the scrub across the tracks is that difference.
  Route route = Paper();
  multibody::EngineOptions off;
  off.lateral_friction = false;
  for (double mu : {0.0, 30.0, 60.0}) {
    SimResult mb = Multibody(route, robot::DefaultRobot(), mu, off);
    SimResult red = Reduced(route, robot::DefaultRobot(), mu);
    REQUIRE(mb.summary.completed);
    REQUIRE(mb.summary.bends.size() == 2);
    CHECK(RelDiff(mb.summary.traverse_time_s, red.summary.traverse_time_s) < 0.01);
    CHECK(std::abs(mb.summary.energy.BalanceError()) < 0.02);
    for (size_t b = 0; b < 2; ++b) {
      REQUIRE(mb.summary.bends[b].covered);
      for (int i = 0; i < 3; ++i) {
        INFO("mu " << mu << ", bend " << b << ", track " << i << ": multibody "
                   << mb.summary.bends[b].mean_u_mm_s[i] << " mm/s, "
                   << mb.summary.bends[b].mid_compression_mm[i] << " mm; reduced "
                   << red.summary.bends[b].mean_u_mm_s[i] << " mm/s, "
                   << red.summary.bends[b].mid_compression_mm[i] << " mm");
        CHECK(RelDiff(mb.summary.bends[b].mean_u_mm_s[i], red.summary.bends[b].mean_u_mm_s[i]) <
              0.02);
        CHECK(std::abs(mb.summary.bends[b].mid_compression_mm[i] -
                       red.summary.bends[b].mid_compression_mm[i]) < 0.5);
      }
    }
    if (mu == 60.0) {
      // With the friction across on, the robot passes at mu 60 with the elbow's track speeds
      // still the reduced model's (within 2 %), but module B's mid-elbow compression differs.
      SimResult on = Multibody(route, robot::DefaultRobot(), 60);
      REQUIRE(on.summary.completed);
      for (int i = 0; i < 3; ++i)
        CHECK(RelDiff(on.summary.bends[0].mean_u_mm_s[i], red.summary.bends[0].mean_u_mm_s[i]) <
              0.02);
      CHECK(std::abs(on.summary.bends[0].mid_compression_mm[1] -
                     red.summary.bends[0].mid_compression_mm[1]) > 1.0);
      CHECK(std::abs(on.summary.energy.BalanceError()) < 0.02);
      CHECK(on.summary.solver_fallbacks == 0);
    }
  }
}

TEST_CASE("Multibody: the cascade's stall mass is 2/3 of the 3-OOD's, as in the reduced model",
          "[multibody]") {
  if (!multibody::Available()) return NotBuilt();
  Route riser = Riser(300);
  auto stall_mass = [&](Layout layout, bool mb) {
    double lo = 1, hi = 16;
    for (int it = 0; it < 8; ++it) {
      const double m = 0.5 * (lo + hi);
      robot::Robot r = With(R"("mass_kg": )" + std::to_string(m));
      const bool passes = mb ? Multibody(riser, r, 0, {}, layout).summary.completed
                             : Reduced(riser, r, 0, layout).summary.completed;
      (passes ? lo : hi) = m;
    }
    return 0.5 * (lo + hi);
  };
  const double m3 = stall_mass(Layout::k3ood, true), mc = stall_mass(Layout::kCascade, true);
  const double r3 = stall_mass(Layout::k3ood, false);
  INFO("multibody: 3-OOD stalls at " << m3 << " kg, cascade at " << mc << " kg; reduced 3-OOD "
                                     << r3 << " kg");
  CHECK(mc / m3 == Approx(2.0 / 3.0).epsilon(0.05));
  CHECK(m3 == Approx(r3).epsilon(0.05));
}
