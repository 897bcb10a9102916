#include "cli/analysis_common.h"

#include "cli/options.h"
#include "core/limits.h"
#include "kinematics/paths.h"

namespace pipeclimb::cli {

void AddWallOptions(CLI::App* sub, WallOptions* opt) {
  sub->add_option("--wall", opt->wall,
                  "Wall distances: auto (analytic for pipes, elbows and bends; the bore mesh for "
                  "the rest) or mesh (the bore mesh everywhere)")
      ->check(CLI::IsMember({"auto", "mesh"}));
  sub->add_option("--tolerance-mm", opt->tolerance_mm, "Bore mesh tessellation tolerance, mm")
      ->check(Decimal(0.001, 50, End::kClosed, End::kClosed, "mm"));
}

void CheckPoseWork(const network::Route& route, const robot::Robot& robot, size_t orientations,
                   double step_mm) {
  const kinematics::Timeline tl = kinematics::MakeTimeline(route, robot);
  const double stations = (tl.end_s_mm - tl.start_s_mm) / step_mm + 2.0 * route.fittings().size() + 1;
  CheckLimit(static_cast<double>(orientations) * stations, limits::kMaxPoseSolves, "--step-mm",
             "poses to solve in " + route.network().file + " (orientations x body-centre stations)",
             "use a larger --step-mm or fewer orientations");
}

AnalysedRoute::AnalysedRoute(const std::string& path, const WallOptions& opt)
    : route(LoadRoute(path)) {
  const analysis::WallMode mode = opt.wall == "mesh" ? analysis::WallMode::kMesh : analysis::WallMode::kAuto;
  if (analysis::WallModel::NeedsMesh(route, mode))
    bore = std::make_unique<geometry::Bore>(route, geometry::MeshOptions{opt.tolerance_mm});
  wall = std::make_unique<analysis::WallModel>(route, bore.get(), mode);
}

}  // namespace pipeclimb::cli
