#include "cli/analysis_common.h"

namespace pipeclimb::cli {

void AddWallOptions(CLI::App* sub, WallOptions* opt) {
  sub->add_option("--wall", opt->wall,
                  "Wall distances: auto (analytic for pipes, elbows and bends; the bore mesh for "
                  "the rest) or mesh (the bore mesh everywhere)")
      ->check(CLI::IsMember({"auto", "mesh"}));
  sub->add_option("--tolerance-mm", opt->tolerance_mm, "Bore mesh tessellation tolerance, mm")
      ->check(CLI::Range(0.001, 50.0));
}

AnalysedRoute::AnalysedRoute(const std::string& path, const WallOptions& opt)
    : route(LoadRoute(path)) {
  const analysis::WallMode mode = opt.wall == "mesh" ? analysis::WallMode::kMesh : analysis::WallMode::kAuto;
  if (analysis::WallModel::NeedsMesh(route, mode))
    bore = std::make_unique<geometry::Bore>(route, geometry::MeshOptions{opt.tolerance_mm});
  wall = std::make_unique<analysis::WallModel>(route, bore.get(), mode);
}

}  // namespace pipeclimb::cli
