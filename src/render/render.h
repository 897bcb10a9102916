// Pictures of a network and its traverse: charts (OpenCV), 3-D frames (OSMesa, offscreen on the
// CPU) and a video of the traverse (OpenCV VideoWriter, VP8 in WebM). OpenCV and OSMesa stay in
// this library's .cpp files.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/simulate.h"
#include "geometry/bore.h"
#include "kinematics/paths.h"
#include "mechanics/poses.h"
#include "network/route.h"
#include "robot/robot.h"
#include "survey/survey.h"

namespace pipeclimb::study {
class Study;
}
namespace pipeclimb::design {
struct Plan;
struct VariantResult;
}  // namespace pipeclimb::design

namespace pipeclimb::render {

struct RenderOptions {
  double mu_deg = 30;
  int frames = 24;
  int width = 1280, height = 720;
  std::string out_dir;
  bool overview = true, frame_images = true, video = true, charts = true;
  /// The video's longest length: it plays the traverse (to the stop, when the robot stops) at
  /// the smallest speed-up of 1, 2, 5 x 10^k that fits (VideoPlan).
  double video_seconds = 10;
  /// Further rolls for the envelope charts and the margin strip, each with why it is shown
  /// ("recommended", "worst: stops soonest"); files get "_" + the first word as a suffix.
  std::vector<std::pair<double, std::string>> chart_rolls;
};

/// The video of a traverse: `frames` at kVideoFps showing `covered_s` seconds of the traverse
/// `speedup` times faster than real time, `seconds` long; then it holds the last pose one second.
inline constexpr double kVideoFps = 8;
struct VideoPlan {
  double speedup = 1, seconds = 0, covered_s = 0;
  int frames = 0;
};
/// The plan for `covered_s` seconds of traverse within `max_seconds` of video.
VideoPlan PlanVideo(double covered_s, double max_seconds);

struct RenderOutputs {
  std::vector<std::string> files;  ///< every file written, relative to out_dir
  double frame_seconds = 0;        ///< mean time to render one frame
};

/// What the pictures show: results computed elsewhere (by a study). Drawing runs no physics.
struct Scene {
  const network::Route* route = nullptr;
  const robot::Robot* robot = nullptr;
  const geometry::Bore* bore = nullptr;
  kinematics::Timeline timeline;
  mechanics::PoseState start;  ///< the robot in the overview
  /// Where the robot stops at the pictures' roll (its first failure), marked on the overview.
  std::optional<mechanics::PoseState> stop;
  std::string stop_label;  ///< "stops: contact, route[7] tee, s = 13717.76 mm"
  int stop_fitting = -1;
  std::vector<mechanics::PoseState> frames;       ///< one pose per frame image, along the traverse
  VideoPlan video;                                ///< the video's length and speed-up
  std::vector<mechanics::PoseState> video_poses;  ///< one pose per video frame
  mechanics::OrientationEnvelope envelope;        ///< compression and margins along s
  /// The charts' further rolls (options.chart_rolls), each with its envelope and stop.
  struct Roll {
    double mu_deg = 0;
    std::string why, suffix;
    mechanics::OrientationEnvelope envelope;
    std::optional<double> stop_s;
    std::string stop_label;
  };
  std::vector<Roll> rolls;
  /// The drives of the speed and slip charts, in the order 3ood, cascade, locked, scheduled.
  std::vector<std::pair<dynamics::Layout, const dynamics::SimResult*>> drives;
  std::vector<kinematics::OrientationPaths> sweep;  ///< mu 0..120 at 1°
  int widest_fitting = 0;  ///< of the paths at mu 30: the fitting of the speed-ratio sweep
};

/// The body-centre positions of the frames along the traverse.
std::vector<double> FrameStations(const kinematics::Timeline& tl, int frames);

/// Asks the study for what the options' pictures need (the study computes; this only gathers).
Scene GatherScene(study::Study& study, const RenderOptions& options);

/// Pixel counts of an image (for tests): not white, grey (the bore), and of the hue of each of
/// `colors` (RGB; within 0.3 x `tol` degrees of hue, saturated, not black).
struct ImageStats {
  int width = 0, height = 0;
  long non_white = 0, grey = 0;
  std::vector<long> color_pixels;
};
ImageStats ReadImageStats(const std::string& path,
                          const std::vector<std::array<uint8_t, 3>>& colors, int tol = 40);

struct VideoInfo {
  int frames = 0, width = 0, height = 0;
};
/// Decodes a video and counts its frames (throws if it cannot be opened).
VideoInfo ReadVideoInfo(const std::string& path);

/// Writes overview.png, frames/frame_NNN.png, traverse.webm and charts/*.png into out_dir.
/// Throws OutputError when a file cannot be written.
RenderOutputs RenderNetwork(const Scene& scene, const RenderOptions& options);

/// The colours of the survey overview (RGB): inspected there and back, not inspected, launch
/// points.
std::array<uint8_t, 3> CoveredColor();
std::array<uint8_t, 3> UncoveredColor();
std::array<uint8_t, 3> LaunchColor();

/// A survey's 3-D overview of the whole line (the survey's results, no physics): every component
/// a tube along its centre line at its nominal bore, in CoveredColor() where it is inspected
/// there and back and UncoveredColor() where not; each launch point labelled (L1, L2, ...) and
/// each route's blocking spot (where it stops at its farthest roll) marked with its check; a
/// legend. Writes a PNG; throws OutputError when it cannot.
void WriteSurveyOverview(const survey::Result& result, const std::string& path, int width = 1280,
                         int height = 720);

/// The smallest normalised margin at each pose (each check's margin over its MarginScale; a
/// failing check without a scale counts -1) and the check that gives it: the route strip's data.
struct MarginAlong {
  std::vector<double> s, v;
  std::vector<std::string> limit;
};
MarginAlong SmallestMargins(const network::Route& route, const robot::Robot& robot,
                            const mechanics::OrientationEnvelope& envelope);

/// A design sweep's feasible-region charts (docs/formats.md "design"): charts/feasible_A_B.png
/// for each pair of varied fields (charts/feasible_A.png for one), 1000 px wide. Returns the
/// files written, relative to `dir`. Throws OutputError when one cannot be written.
std::vector<std::string> WriteDesignCharts(const design::Plan& plan,
                                           const std::vector<design::VariantResult>& results,
                                           const std::string& dir);

/// The charts alone (part of RenderNetwork when options.charts).
void WriteNetworkCharts(const Scene& scene, const RenderOptions& options, RenderOutputs* out);

}  // namespace pipeclimb::render
