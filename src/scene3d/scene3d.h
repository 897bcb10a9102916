// The 3-D scene of a study as glTF 2.0 (docs/formats.md, "GLB"): the bore of every fitting as its
// own node, coloured by its verdict at one orientation, the body centre's path within the reach
// and the first failure, with the numbers behind them as node extras. Written as binary glTF
// (GLB) by tinygltf, the only library here and private to scene3d.cpp.
//
// Coordinates: the mesh in millimetres relative to the bounds' centre, under one root node whose
// matrix takes them to glTF's metres with +Y up (the route's +Z is glTF's +Y).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "geometry/bore.h"
#include "verdicts/verdicts.h"

namespace pipeclimb::study {
class Study;
}

namespace pipeclimb::scene3d {

using geometry::Vec3;

/// What the scene shows of one orientation (results computed by the study; none here).
struct View {
  double mu_deg = 0;
  double end_s_mm = 0;                             ///< where the traverse would end
  std::vector<verdicts::FittingVerdict> fittings;  ///< one per route fitting, in route order
  verdicts::Orientation orientation;               ///< reach, first failure, worst places
  /// The envelope's poses, in order, ending with the failing one when the robot stops.
  std::vector<mechanics::PoseState> poses;
  /// The pose where the robot stops (the last), or null when it gets through.
  const mechanics::PoseState* stop() const {
    return orientation.first_failure && !poses.empty() ? &poses.back() : nullptr;
  }
};

/// Gathers the view of one orientation from the study: its traverse, its envelope (poses every
/// `step_mm` within the reach, with the located extremes) and the verdict of each fitting. The
/// default is `envelope`'s and the charts' spacing, so a report's GLB reuses their poses.
View GatherView(study::Study& study, double mu_deg, double step_mm = 5);

/// The GLB of the route: a root node "network" (the unit and axis change), one child per fitting
/// named "route[i] <type>" (a mesh of its part of the route's bore mesh, the material of its
/// verdict, extras: index, type, description, s range, dimensions, verdict, worst check and
/// margin), "body path" (a line strip), and "first failure" (a marker) when the robot stops.
std::string GlbBytes(const network::Route& route, const geometry::Bore& bore, const View& view);

/// Writes GlbBytes atomically; throws OutputError when it cannot.
void WriteGlb(const network::Route& route, const geometry::Bore& bore, const View& view,
              const std::string& path);

/// The scene's origin: the centre of the bore mesh's bounds (mm). Every position of the GLB and
/// of the view data is relative to it.
Vec3 SceneOrigin(const geometry::Bore& bore);

/// The view data of the report's interactive 3-D view (docs/formats.md, "3-D view"), one JSON
/// object: the GLB as base64, the robot's dimensions and track colours, and for each view (with
/// its label) each fitting's verdict and smallest margin, the first failure, and the poses (body
/// centre, axis, module directions, track radius at each module's rear and front) in mm relative
/// to SceneOrigin. Numbers are rounded to 0.01 mm and 1e-5 (a picture, not a record).
void WriteViewJson(std::ostream& os, const network::Route& route, const robot::Robot& robot,
                   const geometry::Bore& bore, const std::vector<View>& views,
                   const std::vector<std::string>& labels, std::string_view glb);

/// RFC 4648 base64 of bytes.
std::string Base64(std::string_view bytes);

/// The material colour (linear RGB, 0..1) of a verdict, as the report's colours.
std::array<double, 3> VerdictColor(verdicts::Status s);

}  // namespace pipeclimb::scene3d
