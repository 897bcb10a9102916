// Route and bore-mesh building on a long generated route (issue 2: 1,000 fittings < 1 s).
// Run: build/bench/pipeclimb_bench --benchmark_filter=Route
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>

#include "core/files.h"
#include "core/limits.h"
#include "dynamics/simulate.h"
#include "geometry/bore.h"
#include "kinematics/paths.h"
#include "network/route.h"
#include "network/spec.h"
#include "pcf/pcf.h"
#include "verdicts/verdicts.h"

namespace {

// A meander in the horizontal plane with NPS 10 Sch 40 LR elbows, 3D bends and a tee every
// 50 fittings: `n` fittings in all.
std::string MeanderJson(int n) {
  nlohmann::json route = nlohmann::json::array();
  const char* turns[] = {"+y", "+x", "-y", "+x"};
  int k = 0;
  for (int i = 0; route.size() < static_cast<size_t>(n); ++i) {
    if (i % 25 == 24) {
      route.push_back({{"type", "tee"}, {"branch_toward", "+z"}});
    } else {
      route.push_back({{"type", "pipe"}, {"length_mm", 600 + 10 * (i % 7)}});
    }
    if (route.size() >= static_cast<size_t>(n)) break;
    if (i % 2 == 0)
      route.push_back({{"type", "elbow"}, {"angle_deg", 90}, {"toward", turns[k++ % 4]}});
    else
      route.push_back(
          {{"type", "bend"}, {"angle_deg", 90}, {"radius_d", 3}, {"toward", turns[k++ % 4]}});
  }
  nlohmann::json net = {{"format", "pipeclimb-network/1"},
                        {"name", "meander"},
                        {"pipe", {{"nps", "10"}, {"schedule", "40"}}},
                        {"start", {{"point_mm", {0, 0, 0}}, {"direction", "+x"}}},
                        {"route", route}};
  return net.dump();
}

void BM_Route1000(benchmark::State& state) {
  const std::string text = MeanderJson(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    pipeclimb::network::Route route(pipeclimb::network::ReadNetwork(text, "meander"));
    benchmark::DoNotOptimize(route.length());
  }
}
BENCHMARK(BM_Route1000)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_RouteAndBoreMesh1000(benchmark::State& state) {
  const std::string text = MeanderJson(static_cast<int>(state.range(0)));
  size_t faces = 0;
  for (auto _ : state) {
    pipeclimb::network::Route route(pipeclimb::network::ReadNetwork(text, "meander"));
    pipeclimb::geometry::Bore bore(route);
    faces = bore.face_count();
    benchmark::DoNotOptimize(faces);
  }
  state.counters["faces"] = static_cast<double>(faces);
}
BENCHMARK(BM_RouteAndBoreMesh1000)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_AabbTreeBuild1000(benchmark::State& state) {
  const std::string text = MeanderJson(1000);
  pipeclimb::network::Route route(pipeclimb::network::ReadNetwork(text, "meander"));
  for (auto _ : state) {
    pipeclimb::geometry::Bore bore(route);
    bore.BuildTree();
  }
}
BENCHMARK(BM_AabbTreeBuild1000)->Unit(benchmark::kMillisecond);

// `paths --mu all` (120 orientations) on a 1,000-fitting route: the computation (issue 3: < 100
// ms).
void BM_PathsMuAll1000(benchmark::State& state) {
  const std::string text = MeanderJson(1000);
  pipeclimb::network::Route route(pipeclimb::network::ReadNetwork(text, "meander"));
  const auto& robot = pipeclimb::robot::DefaultRobot();
  auto tl = pipeclimb::kinematics::MakeTimeline(route, robot);
  for (auto _ : state) {
    double worst = 0;
    for (int mu = 0; mu < 120; ++mu)
      worst =
          std::max(worst, pipeclimb::kinematics::ComputePaths(route, robot, tl, mu).widest_spread);
    benchmark::DoNotOptimize(worst);
  }
}
BENCHMARK(BM_PathsMuAll1000)->Unit(benchmark::kMillisecond);

// The paper network, 56 s of robot time, 3-OOD at mu 30 (issue 5: under 100 ms), including the
// suspension poses the normal forces come from.
void BM_SimulatePaper(benchmark::State& state) {
  pipeclimb::network::Route route(
      pipeclimb::pcf::LoadNetworkFile(PIPECLIMB_SOURCE_DIR "/networks/mpc3-paper.json"));
  pipeclimb::mechanics::WallModel wall(route, nullptr, pipeclimb::mechanics::WallMode::kAuto);
  pipeclimb::dynamics::SimOptions o;
  o.layout = static_cast<pipeclimb::dynamics::Layout>(state.range(0));
  for (auto _ : state) {
    auto r = pipeclimb::dynamics::Simulate(route, pipeclimb::robot::DefaultRobot(), wall, 30, o);
    benchmark::DoNotOptimize(r.summary.traverse_time_s);
  }
}
BENCHMARK(BM_SimulatePaper)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// PCF import of the largest real file (issue 8), and import + the default check (every 1° of
// mu, 5 mm stations) on both cores. Skipped when ../shared/data/pcf is absent.
const char* kLargestPcf = PIPECLIMB_SOURCE_DIR "/../shared/data/pcf/stress-export_opps_teste2.pcf";

void BM_PcfImportLargest(benchmark::State& state) {
  std::string text;
  try {
    text = pipeclimb::files::ReadInputFile(kLargestPcf, "PCF file",
                                           pipeclimb::limits::kMaxNetworkBytes);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  for (auto _ : state) {
    auto imp = pipeclimb::pcf::ImportPcf(text, kLargestPcf, {});
    benchmark::DoNotOptimize(imp.network.fittings.size());
  }
}
BENCHMARK(BM_PcfImportLargest)->Unit(benchmark::kMillisecond);

void BM_PcfImportAndCheckLargest(benchmark::State& state) {
  std::string text;
  try {
    text = pipeclimb::files::ReadInputFile(kLargestPcf, "PCF file",
                                           pipeclimb::limits::kMaxNetworkBytes);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const auto& robot = pipeclimb::robot::DefaultRobot();
  for (auto _ : state) {
    pipeclimb::network::Route route(pipeclimb::pcf::ImportPcf(text, kLargestPcf, {}).network);
    pipeclimb::mechanics::WallModel wall(route, nullptr, pipeclimb::mechanics::WallMode::kAuto);
    auto r = pipeclimb::verdicts::Check(route, robot, wall, pipeclimb::kinematics::SweepAngles(1.0),
                                        5.0);
    benchmark::DoNotOptimize(r.worst.size());
  }
}
BENCHMARK(BM_PcfImportAndCheckLargest)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
