// Pictures of a network and its traverse: charts (OpenCV), 3-D frames (OSMesa, offscreen on the
// CPU) and a video of the traverse (OpenCV VideoWriter, VP8 in WebM). OpenCV and OSMesa stay in
// this library's .cpp files.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/wall.h"
#include "dynamics/simulate.h"
#include "geometry/bore.h"
#include "network/route.h"
#include "robot/robot.h"

namespace pipeclimb::render {

struct RenderOptions {
  double mu_deg = 30;
  int frames = 24;
  int width = 1280, height = 720;
  std::string out_dir;
  bool overview = true, frame_images = true, video = true, charts = true;
};

struct RenderOutputs {
  std::vector<std::string> files;  ///< every file written, relative to out_dir
  double frame_seconds = 0;        ///< mean time to render one frame
  /// The simulations behind the drive charts (3ood, cascade, locked, scheduled), so a caller
  /// need not run them again.
  std::vector<dynamics::SimResult> simulations;
};

/// Pixel counts of an image (for tests): not white, grey (the bore), and of the hue of each of
/// `colors` (RGB; within 0.3 x `tol` degrees of hue, saturated, not black).
struct ImageStats {
  int width = 0, height = 0;
  long non_white = 0, grey = 0;
  std::vector<long> color_pixels;
};
ImageStats ReadImageStats(const std::string& path, const std::vector<std::array<uint8_t, 3>>& colors, int tol = 40);

struct VideoInfo {
  int frames = 0, width = 0, height = 0;
};
/// Decodes a video and counts its frames (throws if it cannot be opened).
VideoInfo ReadVideoInfo(const std::string& path);

/// Writes overview.png, frames/frame_NNN.png, traverse.webm and charts/*.png into out_dir.
/// Throws std::runtime_error when a file cannot be written.
RenderOutputs RenderNetwork(const network::Route& route, const robot::Robot& robot,
                            const analysis::WallModel& wall, const geometry::Bore& bore,
                            const RenderOptions& options);

}  // namespace pipeclimb::render
