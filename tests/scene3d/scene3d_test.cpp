// The GLB scene (docs/formats.md, "GLB"), read back by tinygltf's reader: one node per fitting with
// its part of the bore, the body path and the first failure, placed where the route is.
#include "scene3d/scene3d.h"

#include <tiny_gltf.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "study/study.h"
#include "support/test_networks.h"

using namespace pipeclimb;

namespace {

tinygltf::Model Load(const std::string& bytes) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromMemory(&m, &err, &warn,
                                              reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<unsigned>(bytes.size()));
  INFO(err << warn);
  REQUIRE(ok);
  return m;
}

const tinygltf::Node* Named(const tinygltf::Model& m, const std::string& name) {
  for (const auto& n : m.nodes)
    if (n.name == name) return &n;
  return nullptr;
}

// The scene-space (metres, +Y up) bounds of every mesh under the root, from the accessors' min
// and max through the root's matrix.
std::pair<Eigen::Vector3d, Eigen::Vector3d> SceneBounds(const tinygltf::Model& m) {
  const tinygltf::Node& root = m.nodes[m.scenes[0].nodes[0]];
  Eigen::Matrix4d M;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) M(r, c) = root.matrix[4 * c + r];
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int child : root.children) {
    const tinygltf::Node& n = m.nodes[child];
    if (n.mesh < 0 || n.name.rfind("route[", 0) != 0) continue;
    for (const auto& p : m.meshes[n.mesh].primitives) {
      const auto& a = m.accessors[p.attributes.at("POSITION")];
      for (int corner = 0; corner < 8; ++corner) {
        Eigen::Vector4d v(corner & 1 ? a.maxValues[0] : a.minValues[0],
                          corner & 2 ? a.maxValues[1] : a.minValues[1],
                          corner & 4 ? a.maxValues[2] : a.minValues[2], 1);
        const Eigen::Vector3d w = (M * v).head<3>();
        lo = lo.cwiseMin(w);
        hi = hi.cwiseMax(w);
      }
    }
  }
  return {lo, hi};
}

}  // namespace

TEST_CASE("A GLB holds each fitting's bore where the route is", "[scene3d]") {
  study::Study study(testing::SourcePath("networks/mpc3-paper.json"), robot::DefaultRobot());
  const scene3d::View view = scene3d::GatherView(study, 30);
  const tinygltf::Model m = Load(scene3d::GlbBytes(study.route(), study.bore(), view));
  const auto& fittings = study.network().fittings;
  // One node per fitting, the body path and the root; the paper's robot passes: no failure.
  CHECK(view.orientation.complete);
  CHECK(m.nodes.size() == fittings.size() + 2);
  REQUIRE(m.scenes.size() == 1);
  const tinygltf::Node& root = m.nodes[m.scenes[0].nodes[0]];
  CHECK(root.name == "network");
  CHECK(root.children.size() == fittings.size() + 1);
  size_t triangles = 0;
  for (size_t i = 0; i < fittings.size(); ++i) {
    const std::string name =
        "route[" + std::to_string(i) + "] " + std::string(network::ToString(fittings[i].type()));
    const tinygltf::Node* n = Named(m, name);
    INFO(name);
    REQUIRE(n);
    REQUIRE(n->mesh >= 0);
    for (const auto& p : m.meshes[n->mesh].primitives)
      triangles += m.accessors[p.indices].count / 3;
    CHECK(n->extras.Get("verdict").Get<std::string>() == "pass");
    CHECK(n->extras.Get("s_to_mm").GetNumberAsDouble() ==
          Approx(study.route().fittings()[i].s1).margin(1e-9));
  }
  CHECK(triangles == study.bore().RouteStats().faces);
  // The route's bounds (its bore's cross-sections, sampled along the centreline) in glTF's frame:
  // metres, (x, y, z) -> (x, z, -y). The mesh lies within the tessellation tolerance of the bore.
  const auto [lo_mm, hi_mm] = study.route().Bounds();
  const Eigen::Vector3d lo(lo_mm.x(), lo_mm.z(), -hi_mm.y()), hi(hi_mm.x(), hi_mm.z(), -lo_mm.y());
  const auto [slo, shi] = SceneBounds(m);
  for (int k = 0; k < 3; ++k) {
    INFO("axis " << k);
    CHECK(slo[k] == Approx(lo[k] / 1000).margin(1e-3));
    CHECK(shi[k] == Approx(hi[k] / 1000).margin(1e-3));
  }
  // The body path runs from the traverse's start to its end (mm, relative to the origin).
  const tinygltf::Node* path = Named(m, "body path");
  REQUIRE(path);
  CHECK(path->extras.Get("from_s_mm").GetNumberAsDouble() ==
        Approx(study.timeline().start_s_mm).margin(1e-6));
  CHECK(path->extras.Get("to_s_mm").GetNumberAsDouble() ==
        Approx(study.timeline().end_s_mm).margin(1e-6));
  CHECK(m.meshes[path->mesh].primitives[0].mode == TINYGLTF_MODE_LINE_STRIP);
}

TEST_CASE("A GLB marks the first failure, the fitting it is in and those not reached",
          "[scene3d]") {
  study::Study study(testing::SourcePath("networks/tee-run-cap-nps10.json"), robot::DefaultRobot());
  const scene3d::View view = scene3d::GatherView(study, 30);
  const tinygltf::Model m = Load(scene3d::GlbBytes(study.route(), study.bore(), view));
  // check's answer for the same orientation: where it stops and why.
  const verdicts::CheckResult& check = study.Check({30}, verdicts::kDefaultStepMm);
  REQUIRE(check.orientations.size() == 1);
  const auto& ff = check.orientations[0].first_failure;
  REQUIRE(ff);
  const tinygltf::Node* marker = Named(m, "first failure");
  REQUIRE(marker);
  CHECK(marker->extras.Get("check").Get<std::string>() == std::string(ff->name()));
  CHECK(marker->extras.Get("index").GetNumberAsInt() == ff->index);
  CHECK(marker->extras.Get("s_mm").GetNumberAsDouble() == Approx(ff->s_mm).margin(1e-9));
  CHECK(m.nodes.size() == study.network().fittings.size() + 3);
  // The marker sits at the body centre where the robot stops.
  const mechanics::PoseState& stop = *study.Traverse(30).failure_pose;
  const tinygltf::Node& root = m.nodes[m.scenes[0].nodes[0]];
  Eigen::Vector3d o;
  for (int k = 0; k < 3; ++k) o[k] = root.extras.Get("origin_mm").Get(k).GetNumberAsDouble();
  for (int k = 0; k < 3; ++k) CHECK(marker->translation[k] + o[k] == Approx(stop.center_W[k]));
  // Fittings: pass before the failing one (or warn), fail there, unreached beyond.
  const double reach = check.orientations[0].reach_mm;
  for (size_t i = 0; i < study.network().fittings.size(); ++i) {
    const tinygltf::Node* n =
        Named(m, "route[" + std::to_string(i) + "] " +
                     std::string(network::ToString(study.network().fittings[i].type())));
    REQUIRE(n);
    const std::string verdict = n->extras.Get("verdict").Get<std::string>();
    INFO("route[" << i << "]: " << verdict);
    if (static_cast<int>(i) == ff->index)
      CHECK(verdict == "fail");
    else if (study.route().fittings()[i].s0 > reach)
      CHECK(verdict == "unreached");
    else
      CHECK((verdict == "pass" || verdict == "warn"));
  }
}

TEST_CASE("The 3-D view's data holds the study's poses and the GLB", "[scene3d]") {
  study::Study study(testing::SourcePath("networks/tee-run-cap-nps10.json"), robot::DefaultRobot());
  const scene3d::View view = scene3d::GatherView(study, 30, 50);
  const std::string glb = scene3d::GlbBytes(study.route(), study.bore(), view);
  std::ostringstream os;
  scene3d::WriteViewJson(os, study.route(), study.robot(), study.bore(), {view}, {"mu 30"}, glb);
  const nlohmann::json j = nlohmann::json::parse(os.str());
  CHECK(j["format"] == "pipeclimb-view3d/1");
  const auto& o = j["orientations"][0];
  const auto& poses = o["poses"];
  REQUIRE(poses["s"].size() == view.poses.size());
  const Eigen::Vector3d origin(j["origin_mm"][0], j["origin_mm"][1], j["origin_mm"][2]);
  const robot::Robot& rb = study.robot();
  for (size_t k = 0; k < view.poses.size(); ++k) {
    const auto& p = view.poses[k];
    CHECK(poses["s"][k].get<double>() == Approx(p.s).margin(0.006));
    for (int a = 0; a < 3; ++a)
      CHECK(poses["c"][k][a].get<double>() + origin[a] == Approx(p.center_W[a]).margin(0.006));
    // Each track drawn as a straight bar through its ends: at the linkages it is at the pose's
    // compressions (rho = free radius - c), within the stroke.
    const double half = 0.5 * rb.module_length_mm;
    const double xr = rb.linkage_offsets_mm[0], xf = rb.linkage_offsets_mm[1];
    for (int m = 0; m < 3; ++m) {
      const double r0 = poses["rho"][k][m][0], r1 = poses["rho"][k][m][1];
      auto at = [&](double x) { return r0 + (r1 - r0) * (x + half) / (2 * half); };
      CHECK(at(xr) == Approx(rb.free_radius_mm - p.modules[m].c_rear).margin(0.02));
      CHECK(at(xf) == Approx(rb.free_radius_mm - p.modules[m].c_front).margin(0.02));
      CHECK(at(xr) >= rb.free_radius_mm - rb.stroke_mm - 0.02);
      CHECK(at(xf) <= rb.free_radius_mm + 0.02);
    }
  }
  // The robot stops in the tee: the failure, and the last pose is the failing one.
  REQUIRE(o["failure"].is_object());
  CHECK(o["failure"]["check"] == std::string(view.orientation.first_failure->name()));
  CHECK(poses["s"].back().get<double>() ==
        Approx(view.orientation.first_failure->s_mm).margin(0.006));
  CHECK(o["fittings"].size() == study.network().fittings.size());
  // The embedded GLB is the page's bore.glb, base64 (4 characters for every 3 bytes).
  CHECK(j["glb_base64"].get<std::string>().size() == 4 * ((glb.size() + 2) / 3));
}
