// What `envelope` and `check` share: the route with its wall model (and the bore mesh when a
// fitting or the mode needs it).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "analysis/wall.h"
#include "cli/common.h"

namespace pipeclimb::cli {

struct WallOptions {
  std::string wall = "auto";  ///< auto | mesh
  double tolerance_mm = 0.2;
};

void AddWallOptions(CLI::App* sub, WallOptions* opt);

/// Throws InputError when `orientations` x the body-centre stations at `step_mm` exceed
/// limits::kMaxPoseSolves (counted before the stations are made).
void CheckPoseWork(const network::Route& route, const robot::Robot& robot, size_t orientations,
                   double step_mm);

/// A route with the query structures the suspension model needs. Not movable: the wall model
/// refers to the route and the bore.
struct AnalysedRoute {
  AnalysedRoute(const std::string& path, const WallOptions& opt);
  network::Route route;
  std::unique_ptr<geometry::Bore> bore;
  std::unique_ptr<analysis::WallModel> wall;
};

}  // namespace pipeclimb::cli
