#include <catch2/catch.hpp>
#include <map>

#include "pcf/pcf.h"
#include "support/test_networks.h"
#include "verdicts/verdicts.h"

using namespace pipeclimb;
using namespace pipeclimb::mechanics;
using namespace pipeclimb::verdicts;
using network::Route;

namespace {

std::map<std::string, Verdict> Run(const std::string& rel, const robot::Robot& robot,
                                   std::vector<double> mus = {0, 30, 60}, double step = 10) {
  Route route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath(rel)));
  std::unique_ptr<geometry::Bore> bore;
  if (WallModel::NeedsMesh(route, WallMode::kAuto)) bore = std::make_unique<geometry::Bore>(route);
  WallModel wall(route, bore.get(), WallMode::kAuto);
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
  // The intrados module rides on its middle roller in the bends: a warning, not a failure.
  CHECK(v["contact"].status == Status::kWarn);
  CHECK(v["contact"].type == "elbow");
}

TEST_CASE("fit fails outside the modules' reach, with margins in mm", "[analysis][check]") {
  auto big = Run("networks/too-big-nps12.json", robot::DefaultRobot(), {0});
  CHECK(big["fit"].status == Status::kFail);
  CHECK(big["fit"].unit == "mm");
  CHECK(big["fit"].margin == Approx(139.25 - 0.5 * (12.75 - 2 * 0.406) * 25.4).margin(1e-6));
  CHECK_THAT(big["fit"].message, Catch::Contains("no wall contact"));
  CHECK(big["contact"].status == Status::kFail);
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
  v = Run("networks/mpc3-paper.json", With(R"("geometry": {"tilt_limit_deg": 1})"));
  CHECK(v["tilt"].status == Status::kFail);
  CHECK(v["tilt"].unit == "deg");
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
      CHECK(v.margin == 2);  // three rollers on the wall
    }
  auto b = Run("tests/networks/tee-into-branch.json", robot::DefaultRobot(), {0});
  CHECK(b["branch"].status == Status::kFail);
  CHECK(b["branch"].index == 1);
  CHECK_THAT(b["branch"].message, Catch::Contains("cannot steer"));
  auto paper = Run("networks/mpc3-paper.json", robot::DefaultRobot(), {0});
  CHECK(paper["branch"].status == Status::kPass);
}

TEST_CASE("A module over an equal tee's branch opening loses its wall", "[analysis][check]") {
  auto v = Run("networks/tee-run-cap-nps10.json", robot::DefaultRobot(), {0, 30, 60}, 10);
  CHECK(v["contact"].status == Status::kFail);
  CHECK(v["contact"].type == "tee");
  CHECK_THAT(v["contact"].message, Catch::Contains("0 of 3 rollers"));
}

TEST_CASE("Check in chunks and on threads equals the verdicts over the whole envelope",
          "[analysis][check]") {
  // 47 m of route: about 9,500 stations, so three chunks of 4,096.
  Route route(
      pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/plant-riser-nps10.json")));
  const robot::Robot& robot = robot::DefaultRobot();
  WallModel wall(route, nullptr, WallMode::kAuto);
  PoseSolver solver(route, robot, wall);
  const std::vector<double> stations = Stations(route, robot, 5.0);
  REQUIRE(stations.size() > 2 * 4096);
  const std::vector<double> mus = {0, 37, 90};
  CheckResult one = Check(route, robot, wall, mus, 5.0, 1),
              two = Check(route, robot, wall, mus, 5.0, 2);
  for (size_t k = 0; k < mus.size(); ++k) {
    std::vector<Verdict> whole = Verdicts(route, robot, ComputeEnvelope(solver, stations, mus[k]));
    const auto& a = one.by_orientation[k].second;
    const auto& b = two.by_orientation[k].second;
    REQUIRE(a.size() == whole.size());
    for (size_t i = 0; i < whole.size(); ++i) {
      INFO(whole[i].name() << " at mu " << mus[k]);
      CHECK(a[i].margin == whole[i].margin);
      CHECK(a[i].s_mm == whole[i].s_mm);
      CHECK(a[i].message == whole[i].message);
      CHECK(b[i].margin == a[i].margin);
      CHECK(b[i].message == a[i].message);
    }
  }
}
