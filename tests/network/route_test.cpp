#include <catch2/catch.hpp>
#include <cmath>

#include "pcf/pcf.h"
#include "support/test_networks.h"

using namespace pipeclimb;
using namespace pipeclimb::network;
using pipeclimb::testing::BuildRoute;
using pipeclimb::testing::NetworkJson;

namespace {

void CheckVec(const Vec3& got, const Vec3& want, double tol = 1e-9) {
  INFO("got " << got.transpose() << " want " << want.transpose());
  CHECK((got - want).norm() < tol);
}

void CheckOrthonormal(const Frame& f) {
  CHECK(f.t.norm() == Approx(1).margin(1e-12));
  CHECK(f.e1.norm() == Approx(1).margin(1e-12));
  CHECK(f.e2.norm() == Approx(1).margin(1e-12));
  CHECK(std::abs(f.t.dot(f.e1)) < 1e-12);
  CHECK(std::abs(f.t.dot(f.e2)) < 1e-12);
  CHECK(std::abs(f.e1.dot(f.e2)) < 1e-12);
  CHECK((f.t.cross(f.e1) - f.e2).norm() < 1e-12);  // right-handed
}

const std::string kStart = R"({"point_mm": [10, 20, 30], "direction": [0, 0, 1]})";
const std::string kPipe = R"({"nps": "10", "schedule": "40"})";

}  // namespace

TEST_CASE("The paper network's centreline is 3024.49 mm", "[route]") {
  Route route(pcf::LoadNetworkFile(pipeclimb::testing::SourcePath("networks/mpc3-paper.json")));
  // 550 + 419 pi/2 + 350 + 419 pi + 150 (the paper's 3023.49 took pi = 3.14)
  CHECK(route.length() == Approx(1050 + 419 * 1.5 * M_PI).margin(1e-9));
  CHECK(route.length() == Approx(3024.49).margin(0.05));
  CheckVec(route.joints().back().p, {619, 0, 131});
  CheckVec(route.joints().back().f.t, {-1, 0, 0});
}

TEST_CASE("End point and direction of every fitting type", "[route]") {
  const Vec3 p0(10, 20, 30), z = Vec3::UnitZ(), x = Vec3::UnitX(), y = Vec3::UnitY();
  const double r10 = 0.5 * (10.75 - 2 * 0.365) * 25.4;
  auto end_of = [&](const std::string& fitting) {
    Route r = BuildRoute(NetworkJson("[" + fitting + "]", kPipe, kStart));
    return std::make_pair(r.joints().back().p, r.joints().back().f.t);
  };
  SECTION("pipe") {
    auto [p, d] = end_of(R"({"type": "pipe", "length_mm": 1234.5})");
    CheckVec(p, p0 + 1234.5 * z);
    CheckVec(d, z);
  }
  SECTION("90° LR elbow: end = p + R t + R n") {
    auto [p, d] = end_of(R"({"type": "elbow", "angle_deg": 90, "toward": "+x"})");
    CheckVec(p, p0 + 381 * z + 381 * x);
    CheckVec(d, x);
  }
  SECTION("45° elbow toward a skew vector (only its perpendicular part counts)") {
    auto [p, d] = end_of(R"({"type": "elbow", "angle_deg": 45, "toward": [0, 2, 5]})");
    double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4);
    CheckVec(p, p0 + 381 * s * z + 381 * (1 - c) * y);
    CheckVec(d, c * z + s * y);
  }
  SECTION("180° SR return: end = p + 2R n, reversed") {
    auto [p, d] =
        end_of(R"({"type": "elbow", "angle_deg": 180, "radius": "short", "toward": "-x"})");
    CheckVec(p, p0 - 508 * x);  // O = 508 for NPS 10
    CheckVec(d, -z);
  }
  SECTION("30° 5D bend") {
    auto [p, d] = end_of(R"({"type": "bend", "angle_deg": 30, "radius_d": 5, "toward": "-y"})");
    double R = 5 * 10 * 25.4, a = M_PI / 6;
    CheckVec(p, p0 + R * std::sin(a) * z - R * (1 - std::cos(a)) * y);
    CheckVec(d, std::cos(a) * z - std::sin(a) * y);
  }
  SECTION("concentric reducer") {
    auto [p, d] = end_of(
        R"({"type": "reducer", "kind": "concentric", "to": {"nps": "8", "schedule": "40"}})");
    CheckVec(p, p0 + 178 * z);
    CheckVec(d, z);
  }
  SECTION("eccentric reducer keeps the flat side in line") {
    auto [p, d] = end_of(
        R"({"type": "reducer", "kind": "eccentric", "flat": "-x", "to": {"nps": "8", "schedule": "40"}})");
    const double r8 = 0.5 * (8.625 - 2 * 0.322) * 25.4;  // NPS 8 Sch 40 from its inch values
    CheckVec(p, p0 + 178 * z - (r10 - r8) * x);
    CheckVec(d, z);
    // the flat side (-x) wall line is straight: inlet and outlet wall points at -x share x
    CHECK((p0 - r10 * x).x() == Approx((p - r8 * x).x()).margin(1e-9));
  }
  SECTION("tee, run") {
    auto [p, d] = end_of(R"({"type": "tee", "branch_toward": "+y"})");
    CheckVec(p, p0 + 2 * 216 * z);
    CheckVec(d, z);
  }
  SECTION("tee, into the branch") {
    auto [p, d] = end_of(R"({"type": "tee", "branch_toward": "+y", "follow": "branch"})");
    CheckVec(p, p0 + 216 * z + 216 * y);
    CheckVec(d, y);
  }
  SECTION("cap") {
    auto [p, d] = end_of(R"({"type": "cap"})");
    CheckVec(p, p0 + 127 * z);
    CheckVec(d, z);
  }
}

TEST_CASE("Frames are orthonormal and parallel-transported", "[route]") {
  Route route = BuildRoute(NetworkJson(R"([
    {"type": "pipe", "length_mm": 500},
    {"type": "elbow", "angle_deg": 90, "toward": "+x"},
    {"type": "pipe", "length_mm": 300},
    {"type": "bend", "angle_deg": 60, "radius_d": 3, "toward": "+y"},
    {"type": "elbow", "angle_deg": 45, "toward": [0, 0, 1]},
    {"type": "pipe", "length_mm": 300},
    {"type": "elbow", "angle_deg": 180, "toward": "-z"},
    {"type": "pipe", "length_mm": 400}])"));
  for (double s = 0; s <= route.length(); s += 7.3) CheckOrthonormal(route.At(s).f);

  // mu = 0 puts e1 on the intrados of the first bend: at its start e1 = inward normal = +x.
  CheckVec(route.At(500).f.e1, Vec3::UnitX(), 1e-12);
  CheckVec(route.At(0).f.e1, Vec3::UnitX(), 1e-12);

  for (const Segment& seg : route.segments()) {
    if (seg.kind != Segment::Kind::kArc) continue;
    // Through an arc the whole frame rotates about b = t x n by the arc angle.
    Vec3 b = seg.f0.t.cross(seg.normal0);
    CheckVec(seg.binormal, b, 1e-12);
    Pose end = SegmentPose(seg, seg.length);
    Eigen::Matrix3d q = Eigen::AngleAxisd(seg.angle_rad, b).toRotationMatrix();
    CheckVec(end.f.t, q * seg.f0.t, 1e-12);
    CheckVec(end.f.e1, q * seg.f0.e1, 1e-12);
    CHECK(end.curvature == Approx(1 / seg.radius));
    // No roll: d e1/ds has no component along e2 (checked by a finite difference).
    const double h = 1e-3;
    for (double u = 0; u + h <= seg.length; u += seg.length / 7) {
      Pose a = SegmentPose(seg, u), c = SegmentPose(seg, u + h);
      CHECK(std::abs((c.f.e1 - a.f.e1).dot(a.f.e2)) / h < 1e-6);
      CHECK((c.p - a.p).norm() == Approx(h).epsilon(1e-6));  // unit speed
    }
  }
  // Position and frame are continuous at every joint.
  for (const Joint& j : route.joints()) {
    Pose before = route.At(j.s - 1e-9), after = route.At(j.s + 1e-9);
    CHECK((before.p - after.p).norm() < 1e-6);
    CHECK((before.f.t - after.f.t).norm() < 1e-6);
    CHECK((before.f.e1 - after.f.e1).norm() < 1e-6);
  }
}

TEST_CASE("Queries by arc length", "[route]") {
  Route route = BuildRoute(NetworkJson(R"([
    {"type": "pipe", "length_mm": 500},
    {"type": "reducer", "kind": "concentric", "to": {"nps": "10", "schedule": "80"}, "length_mm": 200},
    {"type": "elbow", "angle_deg": 90, "radius_mm": 500, "toward": "+y"}])"));
  const double r40 = 0.5 * (273.05 - 2 * 9.271), r80 = 0.5 * (10.75 - 2 * 0.594) * 25.4;
  Pose mid = route.At(600);
  CHECK(mid.fitting == 1);
  CHECK(mid.bore_radius == Approx(0.5 * (r40 + r80)));
  CHECK(mid.curvature == 0);
  Pose arc = route.At(700 + 250 * M_PI / 2);
  CHECK(arc.fitting == 2);
  CHECK(arc.curvature == Approx(1.0 / 500));
  CheckVec(arc.normal, (Vec3(0, 1, -1)).normalized(), 1e-9);
  CHECK(route.At(-5).s == 0);
  CHECK(route.At(1e9).s == Approx(route.length()));
}

TEST_CASE("A route that runs into itself names both fittings", "[route]") {
  // Up, over, down and back under itself: the fourth leg crosses the first.
  try {
    BuildRoute(NetworkJson(R"([
      {"type": "pipe", "length_mm": 2000},
      {"type": "elbow", "angle_deg": 180, "toward": "+x"},
      {"type": "pipe", "length_mm": 1000},
      {"type": "elbow", "angle_deg": 90, "toward": "-x"},
      {"type": "pipe", "length_mm": 3000}])"));
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "route[4]");
    CHECK_THAT(e.message(), Catch::Contains("runs into itself") && Catch::Contains("route[0]"));
    CHECK(e.loc().line == 6);
  }
  // A tight but clean S is accepted.
  CHECK_NOTHROW(BuildRoute(NetworkJson(R"([
      {"type": "elbow", "angle_deg": 180, "toward": "+x"},
      {"type": "elbow", "angle_deg": 180, "toward": "+x"},
      {"type": "elbow", "angle_deg": 180, "toward": "+x"}])")));
}

TEST_CASE("toward parallel to the route is an error at its location", "[route]") {
  try {
    BuildRoute(NetworkJson(R"([{"type": "pipe", "length_mm": 100},
      {"type": "elbow", "angle_deg": 90, "toward": [0, 0, -3]}])"));
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "route[1].toward");
    CHECK(e.loc().line == 2);
    CHECK_THAT(e.message(), Catch::Contains("parallel"));
  }
}
