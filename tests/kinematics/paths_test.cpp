#include "kinematics/paths.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "core/ids.h"
#include "pcf/pcf.h"
#include "support/test_networks.h"

using namespace pipeclimb;
using namespace pipeclimb::kinematics;
using network::Route;
using network::Vec3;
using pipeclimb::testing::BuildRoute;
using pipeclimb::testing::NetworkJson;

namespace {
Route PaperRoute() {
  return Route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/mpc3-paper.json")));
}
}  // namespace

TEST_CASE("The paper's Table I: speed ratios and speeds in the elbow and the return",
          "[kinematics]") {
  Route route = PaperRoute();
  const robot::Robot& robot = robot::DefaultRobot();
  Timeline tl = MakeTimeline(route, robot);
  CHECK(tl.body_speed_mm_s == Approx(16 * M_PI).epsilon(1e-12));  // 12 rpm x 40 mm
  CHECK(tl.body_speed_mm_s == Approx(50.27).margin(0.005));
  // Paper's D_R = D_pipe - L_R with the true pi, at 50.27 mm/s.
  CHECK(tl.traverse_time_s == Approx(56.2).margin(0.05));

  struct Row {
    double mu;
    std::array<double, 3> ratio;       // to four decimals (issue 3)
    std::array<double, 3> paper_mm_s;  // Table I, computed with pi = 3.14
  };
  const Row rows[] = {{0, {0.6706, 1.1647, 1.1647}, {33.69, 58.51, 58.51}},
                      {30, {0.7148, 1.2852, 1.0000}, {35.90, 64.57, 50.24}},
                      {60, {0.8353, 1.3294, 0.8353}, {41.96, 66.78, 41.96}}};
  for (const Row& row : rows) {
    OrientationPaths op = ComputePaths(route, robot, tl, row.mu);
    for (int fit : {1, 3}) {
      for (int i = 0; i < 3; ++i) {
        INFO("mu " << row.mu << " route[" << fit << "] track " << TrackLetter(i));
        const TrackPath& tp = op.fittings[fit].tracks[i];
        CHECK(std::round(tp.speed_ratio * 1e4) / 1e4 == Approx(row.ratio[i]).margin(1e-9));
        CHECK(tp.speed_mm_s == Approx(row.paper_mm_s[i] * M_PI / 3.14).epsilon(5e-4));
      }
    }
    // Straights: every track at the body speed.
    for (int fit : {0, 2, 4})
      for (const auto& tp : op.fittings[fit].tracks)
        CHECK(tp.speed_ratio == Approx(1).margin(1e-12));
  }
  // Timeline: vertical 0-9 s, elbow 9-22 s, ... total 56.2 s.
  OrientationPaths op = ComputePaths(route, robot, tl, 0);
  CHECK(op.fittings[0].t_leave_s == Approx(450 / tl.body_speed_mm_s));
  CHECK(op.fittings[1].t_leave_s - op.fittings[1].t_enter_s ==
        Approx(419 * M_PI / 2 / tl.body_speed_mm_s));
  CHECK(op.fittings[4].t_leave_s == Approx(tl.traverse_time_s));
}

TEST_CASE("In every arc the mean track speed is the body speed", "[kinematics]") {
  Route route = PaperRoute();
  Timeline tl = MakeTimeline(route, robot::DefaultRobot());
  for (double mu = 0; mu < 120; mu += 7.5) {
    OrientationPaths op = ComputePaths(route, robot::DefaultRobot(), tl, mu);
    for (const auto& f : op.fittings) {
      double mean = (f.tracks[0].speed_mm_s + f.tracks[1].speed_mm_s + f.tracks[2].speed_mm_s) / 3;
      CHECK(mean == Approx(tl.body_speed_mm_s).epsilon(1e-12));
      CHECK(f.cos_theta[0] + f.cos_theta[1] + f.cos_theta[2] == Approx(0).margin(1e-12));
    }
  }
}

TEST_CASE("Contact points followed along the route travel the closed-form paths", "[kinematics]") {
  // Second computation: integrate |dc| for c(s) = p(s) + r_w(s) u_i(s), from the frames only.
  std::vector<std::string> files;
  for (const auto& e :
       std::filesystem::directory_iterator(pipeclimb::testing::SourcePath("networks")))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  REQUIRE(files.size() >= 5);
  const robot::Robot& robot = robot::DefaultRobot();
  for (const std::string& file : files) {
    Route route(pcf::LoadNetworkFile(file));
    Timeline tl = MakeTimeline(route, robot);
    for (double mu : {0.0, 30.0, 60.0, 17.3}) {
      OrientationPaths op = ComputePaths(route, robot, tl, mu);
      for (const auto& g : route.fittings()) {
        const FittingPaths& fp = op.fittings[g.index];
        if (fp.corner) continue;
        const double len = g.s1 - g.s0;
        const int n = std::max(8, static_cast<int>(std::ceil(len / 0.5)));
        std::array<double, 3> integrated = {0, 0, 0};
        std::array<Vec3, 3> prev;
        for (int k = 0; k <= n; ++k) {
          // Stay inside the fitting at its ends (At() returns the later segment at a boundary).
          double s = g.s0 + len * k / n;
          s = std::clamp(s, g.s0 + 1e-9, g.s1 - 1e-9);
          network::Pose pose = route.At(s);
          auto u = ModuleDirections(pose.f, mu);
          for (int i = 0; i < 3; ++i) {
            Vec3 c = pose.p + pose.bore_radius * u[i];
            if (k > 0) integrated[i] += (c - prev[i]).norm();
            prev[i] = c;
          }
        }
        for (int i = 0; i < 3; ++i) {
          INFO(file << " mu " << mu << " route[" << g.index << "] track " << TrackLetter(i));
          CHECK(integrated[i] == Approx(fp.tracks[i].path_mm).margin(0.01));
        }
      }
    }
  }
}

TEST_CASE("Two bends in perpendicular planes: inner and outer tracks by hand geometry",
          "[kinematics]") {
  // Up (+z), turn toward +x, then a horizontal turn toward +y.
  Route route = BuildRoute(NetworkJson(R"([
    {"type": "pipe", "length_mm": 400},
    {"type": "elbow", "angle_deg": 90, "toward": "+x"},
    {"type": "pipe", "length_mm": 400},
    {"type": "elbow", "angle_deg": 90, "toward": "+y"},
    {"type": "pipe", "length_mm": 400}])"));
  // mu = 0: A points +x at the start (intrados of the first bend). Carried through the first
  // elbow (a rotation of 90° about +y) it points -z: across the second bend, neither in nor out.
  // B starts at cos120 x + sin120 y; the elbow takes x -> -z and leaves y: B = 0.5 z + 0.866 y,
  // so B is on the inside of the turn toward +y and C (0.5 z - 0.866 y) on the outside.
  network::Pose second = route.At(route.fittings()[3].s0);
  auto u = ModuleDirections(second.f, 0);
  CHECK((u[0] - Vec3(0, 0, -1)).norm() < 1e-9);
  CHECK((u[1] - Vec3(0, std::sqrt(3) / 2, 0.5)).norm() < 1e-9);
  Timeline tl = MakeTimeline(route, robot::DefaultRobot());
  OrientationPaths op = ComputePaths(route, robot::DefaultRobot(), tl, 0);
  const FittingPaths& first = op.fittings[1];
  const FittingPaths& turn = op.fittings[3];
  CHECK(first.cos_theta[0] == Approx(1));
  CHECK(turn.cos_theta[0] == Approx(0).margin(1e-12));
  CHECK(turn.cos_theta[1] == Approx(std::sqrt(3) / 2));
  CHECK(turn.cos_theta[2] == Approx(-std::sqrt(3) / 2));
  const double R = 381, r = route.joints()[0].bore_radius, th = M_PI / 2;
  CHECK(turn.tracks[1].path_mm == Approx(th * (R - r * std::sqrt(3) / 2)));  // inner, shortest
  CHECK(turn.tracks[2].path_mm == Approx(th * (R + r * std::sqrt(3) / 2)));  // outer, longest
  CHECK(turn.tracks[0].path_mm == Approx(th * R));
}

TEST_CASE("A route shorter than the robot has no timeline", "[kinematics]") {
  Route route = BuildRoute(NetworkJson(R"([{"type": "pipe", "length_mm": 150}])"));
  CHECK_THROWS_WITH(
      MakeTimeline(route, robot::DefaultRobot()),
      Catch::Contains(
          "test.json: route: the route (150 mm of centreline) is too short for the robot"));
}
