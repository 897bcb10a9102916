#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "pcf/pcf.h"
#include "support/test_networks.h"
#include "verdicts/traverse.h"
#include "verdicts/verdicts.h"

using namespace pipeclimb;
using namespace pipeclimb::mechanics;
using namespace pipeclimb::verdicts;
using network::Route;

namespace {

std::map<std::string, Verdict> Run(const std::string& rel, const robot::Robot& robot,
                                   std::vector<double> mus = {0, 30, 60}, double step = 10) {
  Route route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath(rel)));
  WallModel wall(route, nullptr, WallMode::kAuto);
  CheckResult res = Check(route, robot, wall, mus, step);
  std::map<std::string, Verdict> out;
  for (const auto& v : res.worst) out[std::string(v.name())] = v;
  return out;
}

robot::Robot With(const std::string& json) {
  return robot::ReadRobot(R"({"format": "pipeclimb-robot/1", )" + json + "}", "t.json");
}

}  // namespace

TEST_CASE("The paper's robot passes its own network", "[analysis][check]") {
  auto v = Run("networks/mpc3-paper.json", robot::DefaultRobot());
  for (const char* name : {"fit", "stroke", "tilt", "chassis", "traction", "branch"}) {
    INFO(name << ": " << v[name].message);
    CHECK(v[name].status == Status::kPass);
  }
  CHECK(v["fit"].margin == Approx(1.25));
  // The intrados module rides on its middle roller in the bends: information, not a warning
  // (docs/model.md §7: contact warns of nothing; one roller holds the bar).
  CHECK(v["contact"].status == Status::kPass);
  CHECK(v["contact"].margin == 1);
}

TEST_CASE("fit fails outside the modules' reach, with margins in mm", "[analysis][check]") {
  auto big = Run("networks/too-big-nps12.json", robot::DefaultRobot(), {0});
  CHECK(big["fit"].status == Status::kFail);
  CHECK(big["fit"].unit == "mm");
  CHECK(big["fit"].margin == Approx(139.25 - 0.5 * (12.75 - 2 * 0.406) * 25.4).margin(1e-6));
  CHECK_THAT(big["fit"].message, Catch::Contains("no wall contact"));
  CHECK(big["contact"].status == Status::kUnreached);  // it never gets in
  auto small = Run("networks/too-small-nps8.json", robot::DefaultRobot(), {0});
  CHECK(small["fit"].status == Status::kFail);
  CHECK(small["fit"].margin == Approx(0.5 * (8.625 - 2 * 0.322) * 25.4 - 123.25).margin(1e-6));
  CHECK_THAT(small["fit"].message, Catch::Contains("cannot enter"));
}

TEST_CASE("stroke, tilt, chassis and traction fail when the robot's limits are tightened",
          "[analysis][check]") {
  auto v = Run("networks/mpc3-paper.json", With(R"("geometry": {"stroke_mm": 3})"));
  CHECK(v["stroke"].status == Status::kFail);
  CHECK(v["stroke"].unit == "mm");
  CHECK(v["stroke"].module >= 0);
  // The bars stay parallel to the body on the paper network (moment balance); on the tee header
  // at mu 12 the body pitches into the NPS 4 opening of route[5] until a bar is at its limit.
  v = Run("networks/tee-run-cap-nps10.json", robot::DefaultRobot(), {12});
  CHECK(v["tilt"].status == Status::kFail);
  CHECK(v["tilt"].unit == "deg");
  CHECK(v["tilt"].index == 5);
  v = Run(
      "networks/mpc3-paper.json",
      With(
          R"("geometry": {"chassis_circumradius_mm": 120}, "checks": {"clearance_margin_mm": 20})"));
  CHECK(v["chassis"].status == Status::kFail);
  v = Run("networks/mpc3-paper.json", With(R"("mass_kg": 6.0)"));
  CHECK(v["traction"].status == Status::kFail);
  CHECK(v["traction"].unit == "N");
  CHECK(v["traction"].type == "pipe");  // the vertical riser
}

TEST_CASE("contact passes in a straight pipe and branch fails into a tee's branch",
          "[analysis][check]") {
  const std::string straight = pipeclimb::testing::NetworkJson(
      R"([{"type": "pipe", "length_mm": 2000}])", R"({"id_mm": 276})",
      R"({"point_mm": [0, 0, 0], "direction": "+x"})");
  Route route = pipeclimb::testing::BuildRoute(straight);
  WallModel wall(route, nullptr, WallMode::kAuto);
  CheckResult res = Check(route, robot::DefaultRobot(), wall, {0, 45}, 20);
  for (const auto& v : res.worst)
    if (v.name() == "contact") {
      CHECK(v.status == Status::kPass);
      CHECK(v.margin == 3);  // three rollers on the wall
    }
  // Into a tee's branch: module A (up) meets the branch opening, as wide as the bore, before
  // the front reaches the turn: nothing holds the body (it rises into the branch), a contact
  // failure; the branch verdict is not reached. On the mesh wall everywhere and on the default
  // mixed wall (the tee followed into its branch meshed, its neighbours analytic: the wall steps
  // by the mesh tolerance at the joint, where Newton fails at single points and the robot goes on
  // past them): the same stop, to the located precision.
  {
    Route route(pcf::LoadNetworkFile(
        pipeclimb::testing::SourcePath("tests/networks/tee-into-branch.json")));
    geometry::Bore bore(route);
    WallModel mesh(route, &bore, WallMode::kMesh);
    WallModel mixed(route, &bore, WallMode::kAuto);
    CheckResult r = Check(route, robot::DefaultRobot(), mesh, {0}, 5.0);
    CheckResult rm = Check(route, robot::DefaultRobot(), mixed, {0}, 5.0);
    REQUIRE(r.orientations[0].first_failure);
    REQUIRE(rm.orientations[0].first_failure);
    CHECK(r.orientations[0].first_failure->name() == "contact");
    CHECK(r.orientations[0].first_failure->index == 1);
    CHECK(r.orientations[0].first_failure->s_mm < BranchStop(route, robot::DefaultRobot()));
    CHECK(rm.orientations[0].first_failure->name() == "contact");
    CHECK_THAT(rm.orientations[0].first_failure->s_mm,
               Catch::Matchers::WithinAbs(r.orientations[0].first_failure->s_mm, 0.05));
  }
  // Where the branch turn comes first (the robot's front reaches it), branch fails there.
  {
    Route route(pcf::LoadNetworkFile(
        pipeclimb::testing::SourcePath("tests/networks/tee-into-branch.json")));
    geometry::Bore bore(route);
    WallModel wall(route, &bore, WallMode::kAuto);
    const double stop = BranchStop(route, robot::DefaultRobot());
    REQUIRE(std::isfinite(stop));
    mechanics::PoseSolver solver(route, robot::DefaultRobot(), wall);
    const PoseState p = solver.Solve(stop, 0);
    const PoseMargins m = Margins(route, robot::DefaultRobot(), p, stop);
    CHECK(m[CheckKind::kBranch] < 0);
    CHECK_THAT(Describe(route, robot::DefaultRobot(), CheckKind::kBranch, p, m),
               Catch::Contains("cannot steer"));
  }
  auto paper = Run("networks/mpc3-paper.json", robot::DefaultRobot(), {0});
  CHECK(paper["branch"].status == Status::kPass);
}

TEST_CASE("A module over an equal tee's branch opening loses its wall", "[analysis][check]") {
  auto v = Run("networks/tee-run-cap-nps10.json", robot::DefaultRobot(), {0, 30, 60}, 10);
  CHECK(v["contact"].status == Status::kFail);
  CHECK(v["contact"].type == "tee");
  CHECK_THAT(v["contact"].message, Catch::Contains("0 of 3 rollers"));
}

TEST_CASE("Check on one thread and on two gives the same orientations", "[analysis][check]") {
  Route route(
      pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/plant-riser-nps10.json")));
  const robot::Robot& robot = robot::DefaultRobot();
  WallModel wall(route, nullptr, WallMode::kAuto);
  const std::vector<double> mus = {0, 37, 90};
  CheckResult one = Check(route, robot, wall, mus, 5.0, 1),
              two = Check(route, robot, wall, mus, 5.0, 2);
  REQUIRE(one.orientations.size() == mus.size());
  for (size_t k = 0; k < mus.size(); ++k) {
    const Orientation &a = one.orientations[k], &b = two.orientations[k];
    CHECK(a.mu_deg == mus[k]);
    CHECK(a.reach_mm == b.reach_mm);
    REQUIRE(a.checks.size() == b.checks.size());
    for (size_t i = 0; i < a.checks.size(); ++i) {
      INFO(a.checks[i].name() << " at mu " << mus[k]);
      CHECK(a.checks[i].margin == b.checks[i].margin);
      CHECK(a.checks[i].s_mm == b.checks[i].s_mm);
      CHECK(a.checks[i].message == b.checks[i].message);
    }
  }
}

TEST_CASE("A robot that cannot enter reaches nothing: fit fails, the rest are unreached",
          "[analysis][check]") {
  Route route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/too-small-nps8.json")));
  WallModel wall(route, nullptr, WallMode::kAuto);
  CheckResult r = Check(route, robot::DefaultRobot(), wall, {0, 60}, 5.0);
  CHECK(r.Overall() == "fail");
  CHECK(r.pass_band_deg.empty());
  CHECK_FALSE(r.recommended_mu_deg);
  for (const Orientation& o : r.orientations) {
    CHECK_FALSE(o.complete);
    CHECK(o.reach_mm == Approx(r.start_s_mm));
    REQUIRE(o.first_failure);
    CHECK(o.first_failure->name() == "fit");
    for (const Verdict& v : o.checks) {
      INFO(v.name());
      if (v.name() == "fit") {
        CHECK(v.status == Status::kFail);
      } else if (v.name() != "branch") {
        CHECK(v.status == Status::kUnreached);  // traction is not "passed" by 1942 N
        CHECK(std::isinf(v.margin));
      }
    }
  }
}

TEST_CASE("The tee header: each orientation stops at its first failure, nothing beyond it",
          "[analysis][check]") {
  Route route(
      pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/tee-run-cap-nps10.json")));
  WallModel wall(route, nullptr, WallMode::kAuto);
  const robot::Robot& robot = robot::DefaultRobot();
  CheckResult r = Check(route, robot, wall, {0, 12, 60, 112}, 5.0);
  for (const Orientation& o : r.orientations) {
    INFO("mu " << o.mu_deg);
    REQUIRE(o.first_failure);
    CHECK_FALSE(o.complete);
    CHECK(o.reach_mm < r.end_s_mm);
    CHECK(o.first_failure->s_mm == Approx(o.reach_mm).margin(0.01));
    CHECK(o.first_failure->type == "tee");
    CHECK(o.first_failure->margin < 0.005);  // located at the failure: on or just past zero
    for (const Verdict& v : o.checks)
      if (v.status != Status::kUnreached) CHECK(v.s_mm <= o.reach_mm + 1e-9);
  }
  // mu 0: module A crosses the NPS 4 opening of route[5] and nothing holds the body there.
  CHECK(r.orientations[0].first_failure->name() == "contact");
  CHECK(r.orientations[0].first_failure->index == 5);
  CHECK(r.Overall() == "fail");
}

TEST_CASE("The paper network passes at every roll: the pass band is the whole period",
          "[analysis][check]") {
  Route route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/mpc3-paper.json")));
  WallModel wall(route, nullptr, WallMode::kAuto);
  std::vector<double> mus;
  for (int k = 0; k < 120; k += 10) mus.push_back(k);
  CheckResult r = Check(route, robot::DefaultRobot(), wall, mus, 5.0);
  CHECK(r.Overall() == "pass");
  REQUIRE(r.pass_band_deg.size() == 1);
  CHECK(r.pass_band_deg[0][0] == 0);
  CHECK(r.pass_band_deg[0][1] == 120);
  REQUIRE(r.recommended_mu_deg);
  // The recommendation has the largest smallest normalised margin of those asked.
  double best = -1;
  for (const Orientation& o : r.orientations) {
    CHECK(o.complete);
    CHECK(o.reach_mm == Approx(r.end_s_mm));
    best = std::max(best, o.min_normalised);
  }
  for (const Orientation& o : r.orientations)
    if (o.mu_deg == *r.recommended_mu_deg) CHECK(o.min_normalised == Approx(best).margin(1e-6));
}

TEST_CASE("A tightened stroke gives a pass band with located edges", "[analysis][check]") {
  // With 3.6 mm of stroke the paper network passes only where the bends compress the modules
  // least: a band whose boundaries are bisected between asked orientations to 0.1 degree.
  Route route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/mpc3-paper.json")));
  WallModel wall(route, nullptr, WallMode::kAuto);
  const robot::Robot robot = With(R"("geometry": {"stroke_mm": 3.6})");
  std::vector<double> mus;
  for (int k = 0; k < 120; k += 5) mus.push_back(k);
  CheckResult r = Check(route, robot, wall, mus, 5.0);
  INFO("overall " << r.Overall());
  REQUIRE(r.Overall() == "partial");
  REQUIRE_FALSE(r.pass_band_deg.empty());
  mechanics::PoseSolver solver(route, robot, wall);
  for (const auto& iv : r.pass_band_deg) {
    INFO("band " << iv[0] << ".." << iv[1]);
    CHECK(iv[0] <= iv[1]);
    // Just inside each located edge the robot passes, a band step outside it stops.
    for (double edge : {iv[0], iv[1]}) {
      const bool wraps = iv[0] == 0 || iv[1] == 120;
      if (wraps && (edge == 0 || edge == 120)) continue;
      const double out = edge == iv[0] ? edge - 0.2 : edge + 0.2;
      CHECK(Traverse(route, robot, solver, edge, 5.0).complete);
      CHECK_FALSE(Traverse(route, robot, solver, out, 5.0).complete);
    }
  }
}

TEST_CASE("A route in a vertical plane: mirrored rolls are reflections of each other",
          "[analysis][check][mirror]") {
  const robot::Robot robot = robot::DefaultRobot();
  SECTION("the paper network: mu and -mu, each traversed and reflected") {
    Route route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/mpc3-paper.json")));
    WallModel wall(route, nullptr, WallMode::kAuto);
    PoseSolver solver(route, robot, wall);
    const auto sum = MirrorSum(route, robot, wall);
    REQUIRE(sum);
    CHECK(*sum == Approx(0).margin(1e-9));  // e1 is the first bend's inward normal, in the plane
    for (double mu : {7.0, 23.0, 41.0}) {
      const double mirror = MirrorRoll(*sum, mu);
      CHECK(mirror == Approx(120 - mu));
      const Traversal t = Traverse(route, robot, solver, mu, 5.0);
      const Traversal m = MirroredTraversal(t, *sum, solver);
      const Traversal d = Traverse(route, robot, solver, mirror, 5.0);  // solved directly
      INFO("mu " << mu);
      CHECK(m.mu_deg == Approx(mirror));
      CHECK(m.complete == d.complete);
      CHECK(m.reach_s == Approx(d.reach_s).margin(kLocateMm));
      for (int c = 0; c < kCheckCount; ++c) {
        INFO("check " << c);
        REQUIRE(m.worst[c].pose.has_value() == d.worst[c].pose.has_value());
        if (!d.worst[c].pose) continue;
        CHECK(m.worst[c].margin == Approx(d.worst[c].margin).margin(1e-3));
        CHECK(m.worst[c].margins[static_cast<CheckKind>(c)] ==
              Approx(d.worst[c].margin).margin(1e-3));
        const PoseState& p = *m.worst[c].pose;
        // The reflected pose is an equilibrium at the mirrored roll (residuals recomputed there)
        // and the one the direct solve finds at the same station.
        CHECK(p.force_residual_n <= 1e-6);
        CHECK(p.moment_residual_nmm <= 1e-6);
        const PoseState q = solver.Solve(p.s, mirror, p.dof);
        REQUIRE(q.balanced);
        CHECK(q.delta_e1 == Approx(p.delta_e1).margin(1e-5));
        CHECK(q.delta_e2 == Approx(p.delta_e2).margin(1e-5));
        CHECK(q.tilt_e1_deg == Approx(p.tilt_e1_deg).margin(1e-5));
        CHECK(q.tilt_e2_deg == Approx(p.tilt_e2_deg).margin(1e-5));
        for (int i = 0; i < 3; ++i) {
          CHECK(q.modules[i].c_front == Approx(p.modules[i].c_front).margin(1e-5));
          CHECK(q.modules[i].c_rear == Approx(p.modules[i].c_rear).margin(1e-5));
        }
        // Against the original pose: the offset across the plane changes sign, along it stays.
        const PoseState& o = *t.worst[c].pose;
        CHECK(p.s == o.s);
        CHECK(p.delta_e1 == Approx(o.delta_e1).margin(1e-9));
        CHECK(p.delta_e2 == Approx(-o.delta_e2).margin(1e-9));
      }
      REQUIRE(m.events.size() == t.events.size());
    }
    // check over a mirror pair (the second reflected) and over each alone (both solved).
    const CheckResult pair = Check(route, robot, wall, {10, 110}, 5.0);
    const CheckResult alone = Check(route, robot, wall, {110}, 5.0);
    for (size_t c = 0; c < alone.orientations[0].checks.size(); ++c) {
      INFO("check " << c);
      CHECK(pair.orientations[1].checks[c].margin ==
            Approx(alone.orientations[0].checks[c].margin).margin(1e-3));
      CHECK(pair.orientations[1].checks[c].status == alone.orientations[0].checks[c].status);
    }
    CHECK(pair.orientations[1].poses < alone.orientations[0].poses / 10);
  }
  SECTION("a horizontal straight whose mu = 0 points across it: the plane is e1's normal") {
    Route route(network::ReadNetwork(
        R"({"format": "pipeclimb-network/1", "pipe": {"id_mm": 276},
            "start": {"point_mm": [0, 0, 0], "direction": "+x", "up": "+y"},
            "route": [{"type": "pipe", "length_mm": 1500}]})",
        "h.json"));
    WallModel wall(route, nullptr, WallMode::kAuto);
    PoseSolver solver(route, robot, wall);
    const auto sum = MirrorSum(route, robot, wall);
    REQUIRE(sum);
    CHECK(*sum == Approx(180).margin(1e-9));  // 2 x 90°: mu and 180° - mu (= 60° - mu mod 120)
    CHECK(MirrorRoll(*sum, 10) == Approx(50));
    const Traversal a = Traverse(route, robot, solver, 10, 5.0);
    const Traversal b = Traverse(route, robot, solver, 50, 5.0);
    const Traversal m = MirroredTraversal(a, *sum, solver);
    for (int c = 0; c < kCheckCount; ++c)
      if (b.worst[c].pose) {
        CHECK(m.worst[c].margin == Approx(b.worst[c].margin).margin(1e-6));
        CHECK(m.worst[c].pose->delta_e1 == Approx(b.worst[c].pose->delta_e1).margin(1e-6));
        CHECK(m.worst[c].pose->delta_e2 == Approx(b.worst[c].pose->delta_e2).margin(1e-6));
      }
  }
  SECTION("routes in three dimensions, or a tee's branch out of the plane, have none") {
    for (const char* net : {"networks/plant-riser-nps10.json", "networks/tee-run-cap-nps10.json"}) {
      Route route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath(net)));
      WallModel wall(route, nullptr, WallMode::kAuto);
      CHECK_FALSE(MirrorSum(route, robot, wall));
    }
  }
}

namespace {
// The benchmark's plant line in small: long-radius NPS 10 elbows that turn the line across, up,
// down and back, joined by 1.6 m straights.
Route PlantLine(int elbows) {
  std::string json = R"({"format": "pipeclimb-network/1", "pipe": {"nps": "10", "schedule": "40"},
      "start": {"point_mm": [0, 0, 1000], "direction": "+x"}, "route": [)";
  const char* turns[] = {"+y", "+x", "+z", "+x", "-y", "+x", "-z", "+x"};
  for (int i = 0; i <= elbows; ++i) {
    json += R"({"type": "pipe", "length_mm": 1600})";
    if (i < elbows)
      json += std::string(R"(, {"type": "elbow", "angle_deg": 90, "radius": "long", "toward": ")") +
              turns[i % 8] + R"("}, )";
  }
  return Route(network::ReadNetwork(json + "]}", "line.json"));
}
}  // namespace

TEST_CASE("A family of equilibria that a roller meeting the wall bounds: no chatter",
          "[analysis][check][family]") {
  // Into the descending elbow (route[12]) at mu 78..91, two modules ride on their middle rollers
  // (a tilt nothing resists) and the family ends where an end roller of a third meets the wall
  // without load. Before its directions were found with that roller off the wall (and a pass was
  // kept only when it lessened the tilt), solves from neighbouring guesses landed on different
  // members: at mu 83 the traverse reported 948 snaps to "the next equilibrium" and 1030 changes
  // of contact (9041 poses); each roll now follows one equilibrium through.
  const Route route = PlantLine(7);
  WallModel wall(route, nullptr, WallMode::kAuto);
  const robot::Robot robot = robot::DefaultRobot();
  PoseSolver solver(route, robot, wall);
  for (double mu = 78; mu < 92; mu += 1) {
    INFO("mu " << mu);
    const Traversal t = Traverse(route, robot, solver, mu, 5.0);
    CHECK(t.complete);
    int snaps = 0;
    for (const auto& e : t.events) snaps += e.module < 0;
    CHECK(snaps == 0);
    CHECK(t.events.size() < 100);
  }
}

TEST_CASE("A section met again in the same state is the section met before",
          "[analysis][check][sections]") {
  // Twelve elbows that turn the line across, up, down and back (the benchmark's plant line in
  // small): most sections repeat one met before. Traversed reusing them and solving every one:
  // the same verdicts, margins, reach and changes of contact.
  const Route route = PlantLine(12);
  WallModel wall(route, nullptr, WallMode::kAuto);
  const robot::Robot robot = robot::DefaultRobot();
  PoseSolver solver(route, robot, wall);
  for (double mu : {0.0, 37.0, 86.0}) {
    INFO("mu " << mu);
    const Traversal reused = Traverse(route, robot, solver, mu, 5.0);
    const Traversal solved = Traverse(route, robot, solver, mu, 5.0, /*reuse_sections=*/false);
    CHECK(reused.poses < 0.75 * solved.poses);  // it did reuse (about 40 % fewer poses)
    CHECK(reused.complete == solved.complete);
    CHECK(reused.reach_s == Approx(solved.reach_s).margin(kLocateMm));
    for (int c = 0; c < kCheckCount; ++c) {
      INFO("check " << c);
      REQUIRE(reused.worst[c].pose.has_value() == solved.worst[c].pose.has_value());
      if (!solved.worst[c].pose) continue;
      CHECK(reused.worst[c].margin ==
            Approx(solved.worst[c].margin).margin(0.1 * (c == 5 ? 1.0 : 0.05)));
    }
    REQUIRE(reused.events.size() == solved.events.size());
    for (size_t j = 0; j < solved.events.size(); ++j) {
      CHECK(reused.events[j].s_mm == Approx(solved.events[j].s_mm).margin(2 * kLocateMm));
      CHECK(reused.events[j].module == solved.events[j].module);
      CHECK(reused.events[j].what == solved.events[j].what);
    }
  }
}
