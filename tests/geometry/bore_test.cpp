#include "geometry/bore.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "support/test_networks.h"

using namespace pipeclimb;
using pipeclimb::geometry::Bore;
using pipeclimb::geometry::MeshStats;
using pipeclimb::network::Route;
using pipeclimb::network::Vec3;
using pipeclimb::testing::BuildRoute;
using pipeclimb::testing::NetworkJson;

namespace {

// Every fitting type, in several planes.
const char* kAllTypes = R"([
  {"type": "pipe", "length_mm": 400},
  {"type": "elbow", "angle_deg": 90, "toward": "+x"},
  {"type": "bend", "angle_deg": 30, "radius_d": 5, "toward": "+y"},
  {"type": "pipe", "length_mm": 300},
  {"type": "tee", "branch_toward": "+z"},
  {"type": "elbow", "angle_deg": 45, "radius": "short", "toward": "-z"},
  {"type": "reducer", "kind": "eccentric", "flat": "-z", "to": {"nps": "8", "schedule": "40"}},
  {"type": "pipe", "length_mm": 300},
  {"type": "reducer", "kind": "concentric", "to": {"nps": "10", "schedule": "40"}},
  {"type": "elbow", "angle_deg": 180, "toward": "+z"},
  {"type": "tee", "branch_toward": "+y", "follow": "branch", "branch": {"nps": "8", "schedule": "40"}},
  {"type": "pipe", "length_mm": 200},
  {"type": "cap"}])";

void CheckClosed(const MeshStats& st) {
  CHECK(st.faces > 0);
  CHECK(st.closed);
  CHECK(st.manifold);
  CHECK(st.outward);
  CHECK(st.volume_mm3 > 0);
}

}  // namespace

TEST_CASE("Every fitting mesh and the route mesh are closed, manifold and outward", "[geometry]") {
  Route route = BuildRoute(NetworkJson(kAllTypes));
  Bore bore(route, {0.2});
  for (size_t i = 0; i < route.fittings().size(); ++i) {
    INFO("route[" << i << "] " << route.network().fittings[i].Describe());
    CheckClosed(bore.FittingStats(static_cast<int>(i)));
  }
  MeshStats all = bore.RouteStats();
  CheckClosed(all);
  // The route mesh is the fittings joined: its volume is their sum.
  double sum = 0;
  for (size_t i = 0; i < route.fittings().size(); ++i)
    sum += bore.FittingStats(static_cast<int>(i)).volume_mm3;
  CHECK(all.volume_mm3 == Approx(sum).epsilon(1e-9));
}

TEST_CASE("Mesh volumes match the analytic volumes within the tessellation tolerance",
          "[geometry]") {
  for (double tol : {1.0, 0.2, 0.05}) {
    Route route = BuildRoute(NetworkJson(R"([
      {"type": "pipe", "length_mm": 750},
      {"type": "bend", "angle_deg": 75, "radius_mm": 600, "toward": "+x"},
      {"type": "cap"}])"));
    Bore bore(route, {tol});
    const double r = route.joints()[0].bore_radius;
    // Every point of an inscribed mesh is within tol of the surface, so |dV| <= tol * area.
    {
      double v = M_PI * r * r * 750, area = 2 * M_PI * r * 750 + 2 * M_PI * r * r;
      MeshStats st = bore.FittingStats(0);
      INFO("cylinder, tol " << tol << ": mesh " << st.volume_mm3 << " analytic " << v);
      CHECK(st.volume_mm3 <= v);
      CHECK(v - st.volume_mm3 <= tol * area);
      CHECK(v - st.volume_mm3 >= 0.1 * tol * area * 0.01);  // it is a polygon, not a circle
    }
    {
      const double R = 600, th = 75 * M_PI / 180;
      double v = M_PI * r * r * R * th;  // Pappus
      double area = 2 * M_PI * r * R * th + 2 * M_PI * r * r;
      MeshStats st = bore.FittingStats(1);
      INFO("torus section, tol " << tol << ": mesh " << st.volume_mm3 << " analytic " << v);
      CHECK(std::abs(v - st.volume_mm3) <= tol * area);
    }
    {
      const double E = 127, a = r / 2;  // straight flange + 2:1 semi-ellipsoidal head
      double v = M_PI * r * r * (E - a) + 2.0 / 3.0 * M_PI * r * r * a;
      MeshStats st = bore.FittingStats(2);
      INFO("cap, tol " << tol << ": mesh " << st.volume_mm3 << " analytic " << v);
      CHECK(std::abs(v - st.volume_mm3) <= tol * st.area_mm2 * 1.05);
    }
  }
}

TEST_CASE("Rays cast from the axis hit the wall at the bore radius", "[geometry]") {
  Route route = BuildRoute(NetworkJson(R"([
    {"type": "pipe", "length_mm": 500},
    {"type": "elbow", "angle_deg": 90, "toward": "+x"},
    {"type": "bend", "angle_deg": 60, "radius_d": 3, "toward": "-y"},
    {"type": "reducer", "kind": "concentric", "to": {"nps": "10", "schedule": "80"}, "length_mm": 150},
    {"type": "pipe", "length_mm": 400}])"));
  const double tol = 0.2;
  Bore bore(route, {tol});
  int checked = 0;
  for (double s = 5; s < route.length() - 5; s += 23.7) {
    network::Pose pose = route.At(s);
    for (int k = 0; k < 12; ++k) {
      double a = 2 * M_PI * k / 12 + 0.1;
      Vec3 dir = std::cos(a) * pose.f.e1 + std::sin(a) * pose.f.e2;
      auto hit = bore.Ray(pose.p, dir);
      REQUIRE(hit.has_value());
      // The exact wall distance along a ray perpendicular to the axis: r for cylinders and cones
      // (within the cone's slope), r for tori (the cross-section is a circle of radius r).
      INFO("s " << s << " angle " << a << " hit " << hit->distance_mm << " r " << pose.bore_radius);
      // Ring vertices lie on the wall; chords between rings cut inside it at the extrados and
      // bulge outside it at the intrados, both within the tolerance.
      CHECK(std::abs(hit->distance_mm - pose.bore_radius) <= tol);
      CHECK(hit->fitting == pose.fitting);
      ++checked;
    }
    CHECK(bore.Inside(pose.p));
    CHECK_FALSE(bore.Inside(pose.p + 1.2 * pose.bore_radius * pose.f.e1));
    CHECK(bore.Distance(pose.p) == Approx(pose.bore_radius).margin(tol + 0.05));
  }
  CHECK(checked > 500);
}

TEST_CASE("A tee's branch is an opening in the wall", "[geometry]") {
  Route route = BuildRoute(NetworkJson(R"([
    {"type": "pipe", "length_mm": 300},
    {"type": "tee", "branch_toward": "+x"},
    {"type": "pipe", "length_mm": 300}])"));
  Bore bore(route, {0.2});
  const Vec3 center = route.fittings()[1].tee_center;
  CHECK(center.isApprox(Vec3(0, 0, 300 + 216)));
  // Towards the branch the ray leaves through the open branch end: no wall.
  CHECK_FALSE(bore.Ray(center, Vec3::UnitX()).has_value());
  // The other way it meets the run's wall at the bore radius.
  auto hit = bore.Ray(center, -Vec3::UnitX());
  REQUIRE(hit.has_value());
  CHECK(hit->distance_mm == Approx(route.joints()[0].bore_radius).margin(0.25));
  CHECK(bore.Inside(center + 200 * Vec3::UnitX()));  // inside the branch stub
}

TEST_CASE("Exported meshes read back closed, in every format", "[geometry]") {
  Route route = BuildRoute(NetworkJson(kAllTypes));
  Bore bore(route, {0.5});
  MeshStats ref = bore.RouteStats();
  auto dir = std::filesystem::temp_directory_path() / "pipeclimb_export_test";
  std::filesystem::create_directories(dir);
  for (const char* ext : {".ply", ".off", ".obj", ".stl"}) {
    std::string path = (dir / (std::string("bore") + ext)).string();
    bore.Write(path);
    MeshStats back = Bore::ReadStats(path);
    INFO(path);
    CHECK(back.faces == ref.faces);
    if (std::string(ext) == ".stl") {
      // Binary STL: an 80-byte header, the count, 50 bytes a triangle; float32 coordinates, so
      // the volume to float precision (points closer than it may merge on reading: no closedness).
      CHECK(std::filesystem::file_size(path) == 84 + 50 * ref.faces);
      CHECK(back.volume_mm3 == Approx(ref.volume_mm3).epsilon(1e-5));
    } else {
      CHECK(back.closed);
      CHECK(back.volume_mm3 == Approx(ref.volume_mm3).epsilon(1e-6));
    }
  }
  CHECK_THROWS_AS(bore.Write((dir / "bore.xyz").string()),
                  InternalError);  // the options check it first
  std::filesystem::remove_all(dir);
}
