// Bounds on input sizes and on the work any option can ask for, so that no input and no option
// makes pipeclimb run away with memory or time (README, "Input limits"). Exceeding one is invalid
// input: exit 2 with a message that names the bound.
#pragma once

#include <cstddef>

namespace pipeclimb::limits {

/// Network and PCF files (a 100,000-fitting route is about 6 MB of JSON).
inline constexpr std::size_t kMaxNetworkBytes = 32u << 20;
/// Robot files.
inline constexpr std::size_t kMaxRobotBytes = 1u << 20;
/// Every co-ordinate of a route, mm.
inline constexpr double kMaxCoordinateMm = 1.0e8;
/// Fittings in one route.
inline constexpr int kMaxFittings = 100000;
/// Orientations in one command (a --sweep of 0.1° over the 120° period).
inline constexpr int kMaxOrientations = 1200;
/// Pose solves of one `check` or `envelope` (orientations x body-centre stations).
inline constexpr double kMaxPoseSolves = 5e7;
/// Per-fitting path records of one `paths` (orientations x fittings).
inline constexpr double kMaxPathRecords = 5e6;
/// Triangles of one bore mesh.
inline constexpr double kMaxMeshFaces = 4e7;
/// Centreline samples of one `export --centerline`.
inline constexpr double kMaxCenterlineSamples = 5e6;
/// Pixels rendered by one `render` (frames x width x height).
inline constexpr double kMaxRenderPixels = 4e9;
/// Integrator steps of one simulation (its time limit / the step).
inline constexpr double kMaxSimulationSteps = 4e6;
/// Variants of one `design` plan (a grid's product of values, or --samples).
inline constexpr std::size_t kMaxDesignVariants = 1000000;

}  // namespace pipeclimb::limits
