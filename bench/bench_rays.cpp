// Ray casting for the suspension model's wall distances, three ways on the same rays: the
// analytic closed forms (WallModel, the default), CGAL AABB trees on the bore mesh (one per
// fitting, as `--wall mesh` uses them, and one over the whole route) and Intel Embree 3 on the
// same mesh. Rays: from near the axis at stations every 7 mm along the route, 12 directions across
// the pipe, tilted ±0.2 along it; items/s is rays per second.
// Run: build/bench/pipeclimb_bench_rays --benchmark_repetitions=3
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <memory>

#include "geometry/bore.h"
#include "mechanics/wall.h"
#include "network/route.h"
#include "pcf/pcf.h"

namespace {

using pipeclimb::network::Vec3;

struct Ray {
  Vec3 o, d;
  double s;
};

struct Scene {
  std::unique_ptr<pipeclimb::network::Route> route;
  std::unique_ptr<pipeclimb::geometry::Bore> bore;
  std::unique_ptr<pipeclimb::mechanics::WallModel> analytic, mesh;
  std::vector<Ray> rays;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Vec3 origin = Vec3::Zero();  // Embree works in float: co-ordinates relative to this
};

Scene& Paper() {
  static Scene* sc = [] {
    auto* s = new Scene;
    s->route = std::make_unique<pipeclimb::network::Route>(
        pipeclimb::pcf::LoadNetworkFile(PIPECLIMB_SOURCE_DIR "/networks/plant-riser-nps10.json"));
    s->bore = std::make_unique<pipeclimb::geometry::Bore>(*s->route,
                                                          pipeclimb::geometry::MeshOptions{0.2});
    s->analytic = std::make_unique<pipeclimb::mechanics::WallModel>(
        *s->route, nullptr, pipeclimb::mechanics::WallMode::kAuto);
    s->mesh = std::make_unique<pipeclimb::mechanics::WallModel>(
        *s->route, s->bore.get(), pipeclimb::mechanics::WallMode::kMesh);
    s->bore->BuildTree();
    for (double st = 100; st < s->route->length() - 100; st += 7) {
      auto pose = s->route->At(st);
      for (int k = 0; k < 12; ++k) {
        double a = 2 * M_PI * k / 12 + 0.05;
        for (double tilt : {-0.2, 0.2}) {
          Vec3 d =
              (std::cos(a) * pose.f.e1 + std::sin(a) * pose.f.e2 + tilt * pose.f.t).normalized();
          s->rays.push_back({pose.p + 1.5 * pose.f.e2, d, st});
        }
      }
    }
    // Embree: the wall faces of the same route mesh (ports are not walls, as for CGAL).
    const auto& m = s->bore->RouteMesh();
    s->origin = m.vertices.front();
    s->device = rtcNewDevice("threads=1");
    s->scene = rtcNewScene(s->device);
    RTCGeometry g = rtcNewGeometry(s->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertices.size()));
    for (size_t i = 0; i < m.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k)
        vb[3 * i + k] = static_cast<float>(m.vertices[i][k] - s->origin[k]);
    size_t walls = 0;
    for (size_t f = 0; f < m.faces.size(); ++f) walls += !m.face_port[f];
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), walls));
    size_t j = 0;
    for (size_t f = 0; f < m.faces.size(); ++f) {
      if (m.face_port[f]) continue;
      for (int k = 0; k < 3; ++k) ib[3 * j + k] = static_cast<unsigned>(m.faces[f][k]);
      ++j;
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(s->scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(s->scene);
    return s;
  }();
  return *sc;
}

double EmbreeRay(const Scene& s, const Ray& r) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  const Vec3 o = r.o - s.origin;
  rh.ray.org_x = static_cast<float>(o.x());
  rh.ray.org_y = static_cast<float>(o.y());
  rh.ray.org_z = static_cast<float>(o.z());
  rh.ray.dir_x = static_cast<float>(r.d.x());
  rh.ray.dir_y = static_cast<float>(r.d.y());
  rh.ray.dir_z = static_cast<float>(r.d.z());
  rh.ray.tnear = 0;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFF;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(s.scene, &ctx, &rh);
  return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<double>::infinity()
                                                  : rh.ray.tfar;
}

template <typename F>
void RunRays(benchmark::State& state, F cast) {
  Scene& s = Paper();
  size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    const Ray& r = s.rays[i++ % s.rays.size()];
    double d = cast(s, r);
    if (std::isfinite(d)) sum += d;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = static_cast<double>(s.bore->face_count());
}

void BM_RaysAnalytic(benchmark::State& state) {
  RunRays(state, [](const Scene& s, const Ray& r) { return s.analytic->Ray(r.o, r.d, r.s); });
}
BENCHMARK(BM_RaysAnalytic);

void BM_RaysCgalPerFitting(benchmark::State& state) {
  RunRays(state, [](const Scene& s, const Ray& r) { return s.mesh->Ray(r.o, r.d, r.s); });
}
BENCHMARK(BM_RaysCgalPerFitting);

void BM_RaysCgalWholeRoute(benchmark::State& state) {
  RunRays(state, [](const Scene& s, const Ray& r) {
    auto h = s.bore->Ray(r.o, r.d);
    return h ? h->distance_mm : std::numeric_limits<double>::infinity();
  });
}
BENCHMARK(BM_RaysCgalWholeRoute);

void BM_RaysEmbree(benchmark::State& state) {
  RunRays(state, [](const Scene& s, const Ray& r) { return EmbreeRay(s, r); });
}
BENCHMARK(BM_RaysEmbree);

// The three agree: largest difference from the analytic distance over all rays, in mm (the
// mesh's chords lie within 0.2 mm of the wall, more along oblique rays).
void BM_RaysAgreement(benchmark::State& state) {
  Scene& s = Paper();
  double cgal = 0, embree = 0, cgal_embree = 0;
  for (auto _ : state) {
    for (const Ray& r : s.rays) {
      double a = s.analytic->Ray(r.o, r.d, r.s), c = s.mesh->Ray(r.o, r.d, r.s),
             e = EmbreeRay(s, r);
      if (std::isfinite(a) && std::isfinite(c)) cgal = std::max(cgal, std::abs(a - c));
      if (std::isfinite(a) && std::isfinite(e)) embree = std::max(embree, std::abs(a - e));
      if (std::isfinite(c) && std::isfinite(e))
        cgal_embree = std::max(cgal_embree, std::abs(c - e));
    }
  }
  state.counters["rays"] = static_cast<double>(s.rays.size());
  state.counters["max_analytic_cgal_mm"] = cgal;
  state.counters["max_analytic_embree_mm"] = embree;
  state.counters["max_cgal_embree_mm"] = cgal_embree;
}
BENCHMARK(BM_RaysAgreement)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
